## c2d_reference.m -- independent reference values for hevctl's lti::c2d (discretize.h).
##
## GNU Octave + octave-control (c2d: SLICOT MB05ND matrix exponential for zoh/foh, SLICOT
## AB04MD bilinear transformation for tustin/prewarp). NOT run in CI: run it by hand when the
## system or a convention changes, and commit the JSON it writes.
##
##   tools/setup-deps.sh --reference
##   octave --no-gui tools/reference/c2d_reference.m
##
## System: the paper's seventh-order H-infinity controller, eq (56),
##   C(s) = (0.23 s^7 + 183.7 s^6 + 2.1e4 s^5 + 5e5 s^4 + 2.1e6 s^3 + 3.1e6 s^2 + 1.53e6 s + 770.2)
##        / (s^7 + 824.4 s^6 + 1.15e5 s^5 + 5.16e6 s^4 + 1.12e8 s^3 + 1.23e9 s^2 + 1.13e9 s + 1.13e7)
## (the coefficients of data/paper.toml [tf.C_hinf]).
##
## Realization: a square-root balanced realization computed here, independently of hevctl:
## Cholesky factors of the gramians by lyapchol (SLICOT SB03OD), Wc = Rc'Rc, Wo = Ro'Ro, and
## [U, S, V] = svd(Ro Rc'), T = Rc' V S^(-1/2), T^-1 = S^(-1/2) U' Ro (Laub et al., IEEE TAC
## 32(2), 1987). The balanced (a, b, c, d) is written to the JSON, so that the C++ test
## discretizes exactly the same continuous model.
##
## Output: tools/reference/c2d_reference.json (next to this script):
##   system        {name, equation, num, den}
##   balanced      {a, b, c, d (row arrays), hankel_singular_values, gramian_residual}
##   omega         30 log-spaced frequencies in [0.1, 100] rad/s
##   continuous    {dcgain, response: [re, im] of C(jw) from the balanced model}
##   cases[]       {method, sample_period, prewarp_rad_s, nstates, dcgain, poles, response}
##                 response[k] = H(e^{j w_k T}) as [re, im], H = c (zI - a)^-1 b + d of
##                 Octave's c2d result, evaluated by a complex linear solve here (not by
##                 polynomials in z, which are ill-conditioned for this controller).
## Conventions: numbers printed with %.17g; complex numbers as [re, im]; poles sorted by real
## then imaginary part.

1;  # a script file

pkg load control

function s = jnum (x)
  if (isnan (x))
    s = "\"NaN\"";
  elseif (isinf (x))
    if (x > 0) s = "\"Inf\""; else s = "\"-Inf\""; endif
  else
    s = sprintf ("%.17g", x);
  endif
endfunction

function s = jrow (v)
  parts = arrayfun (@jnum, v(:).', "UniformOutput", false);
  s = ["[", strjoin(parts, ", "), "]"];
endfunction

function s = jmat (m)
  ## rows of m as an array of row arrays
  rows = cell (1, rows (m));
  for i = 1:numel (rows)
    rows{i} = jrow (m(i, :));
  endfor
  s = ["[", strjoin(rows, ", "), "]"];
endfunction

function s = jcomplex (v)
  parts = cell (1, numel (v));
  for k = 1:numel (v)
    parts{k} = sprintf ("[%s, %s]", jnum (real (v(k))), jnum (imag (v(k))));
  endfor
  s = ["[", strjoin(parts, ", "), "]"];
endfunction

function h = ss_response (a, b, c, d, pts)
  ## c (pI - a)^-1 b + d at each complex point (SISO)
  n = rows (a);
  h = zeros (numel (pts), 1);
  for k = 1:numel (pts)
    h(k) = c * ((pts(k) * eye (n) - a) \ b) + d;
  endfor
endfunction

function r = sortc (r)
  r = r(:);
  [~, k] = sortrows ([real(r), imag(r)]);
  r = r(k);
endfunction

num = [0.23 183.7 2.1e4 5e5 2.1e6 3.1e6 1.53e6 770.2];
den = [1 824.4 1.15e5 5.16e6 1.12e8 1.23e9 1.13e9 1.13e7];
sys0 = ss (tf (num, den));
[A, B, C, D] = ssdata (sys0);

## square-root balancing
Rc = lyapchol (A, B);            # A Rc'Rc + Rc'Rc A' + B B' = 0
Ro = lyapchol (A.', C.');        # A' Ro'Ro + Ro'Ro A + C'C = 0
[U, S, V] = svd (Ro * Rc.');
sig = diag (S);
Si = diag (1 ./ sqrt (sig));
T = Rc.' * V * Si;
Ti = Si * U.' * Ro;
Ab = Ti * A * T; Bb = Ti * B; Cb = C * T; Db = D;
Wc = lyap (Ab, Bb * Bb.'); Wo = lyap (Ab.', Cb.' * Cb);
gram_res = max (norm (Wc - diag (sig), "fro"), norm (Wo - diag (sig), "fro")) / max (sig);
sysb = ss (Ab, Bb, Cb, Db);

w = logspace (-1, 2, 30).';
hc = ss_response (Ab, Bb, Cb, Db, 1i * w);

cases = {};
specs = {{"zoh", 1e-3, 0}, {"zoh", 1e-2, 0}, {"tustin", 1e-3, 0}, {"tustin", 1e-2, 0}, ...
         {"foh", 1e-3, 0}, {"foh", 1e-2, 0}, {"tustin", 1e-3, 50}, {"tustin", 1e-2, 50}};
for i = 1:numel (specs)
  [method, tsam, w0] = specs{i}{:};
  if (w0 > 0)
    sd = c2d (sysb, tsam, "prewarp", w0);
  else
    sd = c2d (sysb, tsam, method);
  endif
  [ad, bd, cd, dd] = ssdata (sd);
  hd = ss_response (ad, bd, cd, dd, exp (1i * w * tsam));
  dc = cd * ((eye (rows (ad)) - ad) \ bd) + dd;
  if (w0 > 0)
    pw = jnum (w0);
  else
    pw = "null";
  endif
  cases{end+1} = sprintf (["{\"method\": \"%s\", \"sample_period\": %s, \"prewarp_rad_s\": %s, " ...
                           "\"nstates\": %d, \"dcgain\": %s, \"poles\": %s, \"response\": %s}"], ...
                          method, jnum (tsam), pw, rows (ad), jnum (dc), ...
                          jcomplex (sortc (eig (ad))), jcomplex (hd));
endfor

v = ver ("control");
txt = ["{\n", ...
       sprintf("  \"source\": \"GNU Octave %s, control %s, script tools/reference/c2d_reference.m\",\n", ...
               version (), v.Version), ...
       sprintf("  \"generated\": \"%s\",\n", datestr (now (), "yyyy-mm-ddTHH:MM:SS")), ...
       "  \"conventions\": \"response[k] = H(e^{j omega_k T}) (discrete) or C(j omega_k) (continuous) as [re, im]; ", ...
       "matrices as arrays of rows; numbers %.17g\",\n", ...
       sprintf("  \"system\": {\"name\": \"C_hinf\", \"equation\": \"56\", \"num\": %s, \"den\": %s},\n", ...
               jrow (num), jrow (den)), ...
       sprintf("  \"balanced\": {\"a\": %s, \"b\": %s, \"c\": %s, \"d\": %s, \"hankel_singular_values\": %s, \"gramian_residual\": %s},\n", ...
               jmat (Ab), jmat (Bb), jmat (Cb), jmat (Db), jrow (sig), jnum (gram_res)), ...
       sprintf("  \"omega\": %s,\n", jrow (w)), ...
       sprintf("  \"continuous\": {\"dcgain\": %s, \"response\": %s},\n", ...
               jnum (Db - Cb * (Ab \ Bb)), jcomplex (hc)), ...
       "  \"cases\": [\n    ", strjoin(cases, ",\n    "), "\n  ]\n}\n"];

[dir, ~] = fileparts (mfilename ("fullpath"));
fn = fullfile (dir, "c2d_reference.json");
fid = fopen ([fn ".tmp"], "w");
fputs (fid, txt);
fclose (fid);
rename ([fn ".tmp"], fn);
printf ("wrote %s (gramian residual %.3g, HSV %s)\n", fn, gram_res, mat2str (sig.', 4));
