## hinf_reference.m -- independent reference for hevctl's mixed-sensitivity H-infinity synthesis.
##
## GNU Octave + octave-control (its mixsyn/hinfsyn wrap SLICOT SB10FD with its own
## gamma-iteration, SB10AD-like). NOT run in CI: run by hand, commit the JSON it writes.
##
##   tools/setup-deps.sh --reference
##   octave --no-gui tools/reference/hinf_reference.m
##
## Problem: the paper's eq (55) weights on the nominal plant eq (28):
##   W1 = 2/(s^2+s+0.01), W2 = 5, W3 = (100s+1)/(s+100), G_N = 5e7/(s^5+691.7s^4+...).
## Output (tools/reference/hinf_reference.json): gamma of Octave's mixsyn, the closed-loop
## norm of its controller, the norm of the paper's eq (56) controller in the same loop,
## and the median wall time of mixsyn over 20 runs (for the speed comparison of issue 5).

1;
pkg load control

G  = tf (5e7, [1 691.7 1.95e4 6.17e4 5.08e4 25.4]);
W1 = tf (2, [1 1 0.01]);
W2 = tf (5, 1);
W3 = tf ([100 1], [1 100]);
C56 = tf ([0.23 183.7 2.1e4 5e5 2.1e6 3.1e6 1.53e6 770.2], ...
          [1 824.4 1.15e5 5.16e6 1.12e8 1.23e9 1.13e9 1.13e7]);

[K, N, gam] = mixsyn (G, W1, W2, W3);

ncl = norm (N, inf);
P = augw (G, W1, W2, W3);
N56 = lft (P, C56);
n56 = norm (N56, inf);
ch56 = [norm(N56(1,1), inf), norm(N56(2,1), inf), norm(N56(3,1), inf)];
order = size (K.a, 1);

times = zeros (1, 20);
for i = 1:20
  t0 = tic ();
  mixsyn (G, W1, W2, W3);
  times(i) = toc (t0);
endfor
tmed = median (times);

fid = fopen (fullfile (fileparts (mfilename ("fullpath")), "hinf_reference.json"), "w");
fprintf (fid, "{\n");
fprintf (fid, "  \"generated_by\": \"tools/reference/hinf_reference.m (GNU Octave %s, control %s)\",\n", ...
         OCTAVE_VERSION, pkg ("describe", "control"){1}.version);
fprintf (fid, "  \"mixsyn_gamma\": %.17g,\n", gam);
fprintf (fid, "  \"mixsyn_closed_loop_norm\": %.17g,\n", ncl);
fprintf (fid, "  \"mixsyn_controller_order\": %d,\n", order);
fprintf (fid, "  \"eq56_closed_loop_norm\": %.17g,\n", n56);
fprintf (fid, "  \"eq56_channel_norms\": [%.17g, %.17g, %.17g],\n", ch56);
fprintf (fid, "  \"mixsyn_median_seconds\": %.6g\n", tmed);
fprintf (fid, "}\n");
fclose (fid);
printf ("gamma %.6f  cl norm %.6f  order %d  eq56 norm %.6f  median %.4f s\n", gam, ncl, order, n56, tmed);
