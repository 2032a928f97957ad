// SPDX-License-Identifier: GPL-3.0-or-later
//
// Internal header: the one place where the SLICOT (Fortran 77) routines used by hevctl are
// declared, plus small helpers for calling them. Not installed, not included by public headers.
//
// ABI (Debian libslicot 5.0+20101122, built with gfortran >= 8, LP64):
// - every argument is passed by reference; INTEGER and LOGICAL are 32-bit `int`,
//   DOUBLE PRECISION is `double`, COMPLEX*16 is `std::complex<double>`, and matrices are
//   column-major with an explicit leading dimension (Eigen's default storage);
// - each CHARACTER argument adds a hidden length argument at the end of the list, in the
//   order of the character arguments. Since GCC 8 gfortran passes these as `size_t`
//   (gfortran manual, "Argument passing conventions"); GCC <= 7 used `int`. Passing `int`
//   (as older Octave builds did) happens to work on x86-64 because CHARACTER*1 dummies never
//   read the length, but it is not the documented ABI, so `FortranCharLen` is `size_t`.
// - INFO < 0 (an illegal argument) makes SLICOT call XERBLA, which prints and STOPs the
//   whole process: callers must validate every size and leading dimension before calling.
//
// Argument lists were checked against the SLICOT 5.0 sources. Differences to other releases:
// AB13DD has no BWORK argument in 5.0 and later (4.5 had `..., CWORK, LCWORK, BWORK, INFO`);
// the other routines declared here have the same argument lists in 4.5, 5.0 and 5.7.

#pragma once

#include <complex>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace hevctl::lti::slicot {

using FortranCharLen = std::size_t;
using FortranLogical = int;

// NOLINTBEGIN(readability-identifier-naming): the Fortran symbols are lower case with "_".
extern "C" {

// Balancing of the system matrix [A B; C 0] by a diagonal similarity.
void tb01id_(const char* job, const int* n, const int* m, const int* p, double* maxred, double* a,
             const int* lda, double* b, const int* ldb, double* c, const int* ldc, double* scale,
             int* info, FortranCharLen job_len);

// L-infinity norm of a (descriptor) system (Bruinsma–Steinbuch). SLICOT 5.0 argument list.
void ab13dd_(const char* dico, const char* jobe, const char* equil, const char* jobd, const int* n,
             const int* m, const int* p, double* fpeak, double* a, const int* lda, double* e,
             const int* lde, double* b, const int* ldb, double* c, const int* ldc, double* d,
             const int* ldd, double* gpeak, const double* tol, int* iwork, double* dwork,
             const int* ldwork, std::complex<double>* cwork, const int* lcwork, int* info,
             FortranCharLen dico_len, FortranCharLen jobe_len, FortranCharLen equil_len,
             FortranCharLen jobd_len);

// H2 or L2 norm (a DOUBLE PRECISION FUNCTION). A, B, C, D are overwritten.
double ab13bd_(const char* dico, const char* jobn, const int* n, const int* m, const int* p,
               double* a, const int* lda, double* b, const int* ldb, double* c, const int* ldc,
               double* d, const int* ldd, int* nq, const double* tol, double* dwork,
               const int* ldwork, int* iwarn, int* info, FortranCharLen dico_len,
               FortranCharLen jobn_len);

// H-infinity (sub)optimal controller with gamma iteration (Glover–Doyle formulas).
void sb10ad_(const int* job, const int* n, const int* m, const int* np, const int* ncon,
             const int* nmeas, double* gamma, double* a, const int* lda, double* b, const int* ldb,
             double* c, const int* ldc, double* d, const int* ldd, double* ak, const int* ldak,
             double* bk, const int* ldbk, double* ck, const int* ldck, double* dk, const int* lddk,
             double* ac, const int* ldac, double* bc, const int* ldbc, double* cc, const int* ldcc,
             double* dc, const int* lddc, double* rcond, const double* gtol, const double* actol,
             int* iwork, const int* liwork, double* dwork, const int* ldwork, FortranLogical* bwork,
             const int* lbwork, int* info);

// H-infinity suboptimal controller for a given gamma.
void sb10fd_(const int* n, const int* m, const int* np, const int* ncon, const int* nmeas,
             const double* gamma, double* a, const int* lda, double* b, const int* ldb, double* c,
             const int* ldc, double* d, const int* ldd, double* ak, const int* ldak, double* bk,
             const int* ldbk, double* ck, const int* ldck, double* dk, const int* lddk,
             double* rcond, const double* tol, int* iwork, double* dwork, const int* ldwork,
             FortranLogical* bwork, int* info);

// Balanced truncation (square-root / balancing-free) model reduction.
void ab09ad_(const char* dico, const char* job, const char* equil, const char* ordsel, const int* n,
             const int* m, const int* p, int* nr, double* a, const int* lda, double* b,
             const int* ldb, double* c, const int* ldc, double* hsv, const double* tol, int* iwork,
             double* dwork, const int* ldwork, int* iwarn, int* info, FortranCharLen dico_len,
             FortranCharLen job_len, FortranCharLen equil_len, FortranCharLen ordsel_len);

// Additive spectral decomposition: A <- inv(U) A U block diagonal, the leading NDIM x NDIM
// block with the eigenvalues in the domain of interest (STDOM = 'S', DICO = 'C': Re < ALPHA).
// Argument list from the SLICOT 5.7 source, which lists no revision since the 1998 original
// (the symbol is in Debian's 5.0 library). LDWORK >= max(1, 3 N) for JOBA = 'G'.
void tb01kd_(const char* dico, const char* stdom, const char* joba, const int* n, const int* m,
             const int* p, const double* alpha, double* a, const int* lda, double* b,
             const int* ldb, double* c, const int* ldc, int* ndim, double* u, const int* ldu,
             double* wr, double* wi, double* dwork, const int* ldwork, int* info,
             FortranCharLen dico_len, FortranCharLen stdom_len, FortranCharLen joba_len);
// Transfer matrix of a state-space system, as row or column polynomial vectors.
void tb04ad_(const char* rowcol, const int* n, const int* m, const int* p, double* a,
             const int* lda, double* b, const int* ldb, double* c, const int* ldc, double* d,
             const int* ldd, int* nr, int* index, double* dcoeff, const int* lddcoe, double* ucoeff,
             const int* lduco1, const int* lduco2, const double* tol1, const double* tol2,
             int* iwork, double* dwork, const int* ldwork, int* info, FortranCharLen rowcol_len);

// LAPACK (not SLICOT, but called through the same conventions): eigenvalues of a general
// matrix; DGEEV balances (permutes and scales) first, as MATLAB's eig.
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info, FortranCharLen jobvl_len,
            FortranCharLen jobvr_len);

}  // extern "C"
// NOLINTEND(readability-identifier-naming)

// Thrown when a SLICOT routine reports INFO != 0 where the caller has no status to return.
class SlicotError : public std::runtime_error {
 public:
  SlicotError(const std::string& routine, int info, const std::string& meaning)
      : std::runtime_error("SLICOT " + routine + " failed with INFO = " + std::to_string(info) +
                           (meaning.empty() ? std::string() : ": " + meaning)),
        routine_(routine),
        info_(info) {}
  const std::string& routine() const { return routine_; }
  int info() const { return info_; }

 private:
  std::string routine_;
  int info_;
};

// Eigenvalues of a square matrix by LAPACK DGEEV (balanced, so that badly scaled matrices
// such as TB01ID's output keep their small eigenvalues to full relative accuracy; Eigen's
// EigenSolver does not balance). Complex pairs come out exactly conjugate. Throws
// SlicotError (routine "DGEEV") if the QR algorithm fails.
std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& a);

// A Fortran leading dimension: max(1, rows).
inline int leading_dimension(const Eigen::MatrixXd& x) {
  return x.rows() > 0 ? static_cast<int>(x.rows()) : 1;
}

// Converts an Eigen size to a Fortran INTEGER, refusing sizes that do not fit.
inline int fortran_int(Eigen::Index value) {
  if (value < 0 || value > 0x7fffffff) {
    throw std::invalid_argument("size " + std::to_string(value) +
                                " does not fit a Fortran INTEGER");
  }
  return static_cast<int>(value);
}

// A pointer Fortran may receive even for an empty matrix (never dereferenced then).
inline double* fortran_data(Eigen::MatrixXd& x) {
  static double dummy = 0.0;
  return x.size() > 0 ? x.data() : &dummy;
}

}  // namespace hevctl::lti::slicot
