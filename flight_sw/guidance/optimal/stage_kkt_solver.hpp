#pragma once
// Structure-exploiting solver for Ipopt's augmented system of a multi-stage (optimal-control) NLP.
//
// Ipopt's augmented system, rows ordered [x | s | c | d]:
//   [ W + Sx    0    Jc^T   Jd^T ] [dx ]   [rx]
//   [   0      Ss     0     -I   ] [ds ] = [rs]
//   [  Jc       0   -dc      0   ] [dyc]   [rc]
//   [  Jd      -I     0    -dd   ] [dyd]   [rd]
// Each inequality's (slack, dual) pair is eliminated exactly first (Ss > 0: one positive and one
// negative pivot, and Jd^T Jd / q added to its stage). What remains, the primal rows and the equality
// duals, is block tridiagonal by stage (stage k couples only to k - 1 and k + 1) plus a few "arrow" rows
// that couple to every stage (the free final time). Each stage block is factorised densely with
// Bunch-Kaufman pivoting (LAPACK dsytrf) after the Schur complement of the previous stage, so a stage
// that holds a defect's dual together with the state it defines is always well pivoted. The inertia
// (number of negative eigenvalues) is exact by Sylvester's law; Ipopt's inertia correction needs it.
//
// Pure algorithm: no Ipopt types, no threads, no I/O. Analyse allocates; Factor and Solve do not.
#include <cstdint>
#include <string>
#include <vector>

namespace fsvf::guidance {

/// Where each row of the augmented system belongs (built by the NLP that knows its own stages).
struct KktLayout {
  enum class Kind : std::uint8_t { kPrimal, kSlack, kEqDual, kIneqDual };
  static constexpr int kArrow = -1;
  std::vector<Kind> kind;   ///< per row
  std::vector<int> stage;   ///< kPrimal / kEqDual: stage index or kArrow; kSlack / kIneqDual: pair index
  int num_stages = 0;
  int num_pairs = 0;
  [[nodiscard]] int Dimension() const { return static_cast<int>(kind.size()); }
  bool operator==(const KktLayout&) const = default;
};

class StageKktSolver {
 public:
  enum class Status { kOk, kSingular, kUnsupported };

  /// Reads the pattern (1-based triplets, either triangle, duplicates summed) and plans the storage.
  /// kUnsupported (with Error()) when an entry couples rows the layout says cannot be coupled.
  Status Analyse(const KktLayout& layout, int n, int nz, const int* irn, const int* jcn);
  /// Factorises the matrix with values a[0..nz) in the analysed pattern. neg_eigenvalues: inertia.
  /// kUnsupported if the last Analyse failed.
  Status Factor(const double* a, int& neg_eigenvalues);
  /// Solves in place with the last successful factorisation.
  void Solve(double* rhs);

  [[nodiscard]] const std::string& Error() const { return error_; }

 private:
  struct Stage {
    int size = 0;
    std::vector<int> rows;        // global row of each local index
    std::vector<int> coupled;     // local indices of stage + 1 coupled to this stage (sorted)
    int d_off = 0;                // arena: size x size, column-major, lower triangle used
    int e_off = 0;                // arena: coupled.size() x size (row-major by coupled row)
    int f_off = 0;                // arena: arrow x size (row-major by arrow row)
    std::vector<int> ipiv;
    std::vector<double> x;        // size x (coupled + arrow), column-major: M^-1 [E^T F^T]
    int z_off = 0;                // offset in the solve vector
  };
  struct Pair {
    int s_row = -1, d_row = -1;
    int stage = -2;               // stage of its Jd entries (-2: none yet)
    int s_off = -1, c_off = -1, dd_off = -1;
    int jd_begin = 0, jd_end = 0;  // entries in jd_loc_ / arena[jd_off_ + i]
    double inv_s = 0.0, c = 0.0, inv_q = 0.0;
  };

  Status Fail(std::string message);
  [[nodiscard]] int MaxStageSize() const;
  static int CountNegative(const double* a, int n, const int* ipiv);

  int n_ = 0, nz_ = 0;
  KktLayout layout_;
  std::vector<int> local_;        // per row: local index in its stage / arrow / pair
  std::vector<Stage> stages_;
  std::vector<int> arrow_rows_;
  int dt_off_ = 0;
  std::vector<int> dt_ipiv_;
  std::vector<Pair> pairs_;
  std::vector<int> jd_loc_;       // local index (in the pair's stage) of each Jd entry
  int jd_off_ = 0;
  std::vector<int> dest_;         // per triplet: arena offset (-1: structurally ignored)
  std::vector<double> arena_;
  std::vector<double> z_;         // solve workspace (stages then arrow)
  std::vector<double> work_;      // dsytrf workspace
  bool analysed_ = false;
  bool factored_ = false;
  std::string error_;
};

}  // namespace fsvf::guidance
