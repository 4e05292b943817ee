#include "pdeode/numerics/dense_eigenvalues.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <lapacke.h>

#include <cstdlib>
#include <mutex>
#include <string>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

namespace {

using Dgeev = decltype(&LAPACKE_dgeev);
using GetThreads = int (*)();
using SetThreads = void (*)(int);

/// LAPACKE and the thread controls of the BLAS behind it (OpenBLAS, the Debian alternative for
/// liblapack.so.3 that tools/setup.sh installs; the reference LAPACK has none).
struct Lapack {
  Dgeev dgeev = nullptr;
  GetThreads get_threads = nullptr;
  SetThreads set_threads = nullptr;
  std::string failure;
};

/// Loaded on the first dense spectrum rather than linked. OpenBLAS starts one busy-waiting thread
/// per core when it is loaded, unless OPENBLAS_NUM_THREADS says otherwise; the spectra here
/// already run two at a time and ranks of an MPI batch share the cores, so its threads would only
/// take them from the callers. It is loaded after OPENBLAS_NUM_THREADS=1 is set (a value the user
/// set is kept). Processes that never need a dense spectrum do not load it at all.
const Lapack& LoadLapack() {
  static Lapack lapack;
  static std::once_flag once;
  std::call_once(once, [] {
    setenv("OPENBLAS_NUM_THREADS", "1", /*overwrite=*/0);
    void* library = dlopen("liblapacke.so.3", RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) {
      lapack.failure = fmt::format("cannot load LAPACKE ({}); install liblapacke (tools/setup.sh does)", dlerror());
      return;
    }
    lapack.dgeev = reinterpret_cast<Dgeev>(dlsym(library, "LAPACKE_dgeev"));
    if (lapack.dgeev == nullptr) lapack.failure = "liblapacke.so.3 has no LAPACKE_dgeev";
    lapack.get_threads = reinterpret_cast<GetThreads>(dlsym(library, "openblas_get_num_threads"));
    lapack.set_threads = reinterpret_cast<SetThreads>(dlsym(library, "openblas_set_num_threads"));
  });
  if (lapack.dgeev == nullptr) throw NumericalError(fmt::format("dense eigenvalues: {}", lapack.failure));
  return lapack;
}

/// One BLAS thread while any dense spectrum runs, the caller's count restored after the last.
/// A process that loaded OpenBLAS before (numpy, in the Python module) has its threads: their
/// blocked sums split differently, and the same loop's eigenvalues would differ in the last
/// digits between `pdeode run` and `pdeode.run`.
class OneBlasThread {
 public:
  explicit OneBlasThread(const Lapack& lapack) : lapack_(lapack) {
    if (lapack_.get_threads == nullptr || lapack_.set_threads == nullptr) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (active_++ == 0) {
      saved_ = lapack_.get_threads();
      if (saved_ != 1) lapack_.set_threads(1);
    }
  }
  ~OneBlasThread() {
    if (lapack_.get_threads == nullptr || lapack_.set_threads == nullptr) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--active_ == 0 && saved_ != 1) lapack_.set_threads(saved_);
  }
  OneBlasThread(const OneBlasThread&) = delete;
  OneBlasThread& operator=(const OneBlasThread&) = delete;

 private:
  const Lapack& lapack_;
  static inline std::mutex mutex_;
  static inline int active_ = 0;
  static inline int saved_ = 1;
};

}  // namespace

Eigen::VectorXcd DenseEigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  if (a.rows() != a.cols()) {
    throw InputError(fmt::format("eigenvalues of a {} x {} matrix: it must be square", a.rows(), a.cols()));
  }
  if (!a.allFinite()) throw InputError("eigenvalues of a matrix with a non-finite entry");
  const lapack_int n = static_cast<lapack_int>(a.rows());
  if (n == 0) return {};
  const Lapack& lapack = LoadLapack();
  const OneBlasThread one_thread(lapack);
  Eigen::MatrixXd work = a;  // dgeev overwrites its input; column-major, leading dimension n
  Eigen::VectorXd re(n);
  Eigen::VectorXd im(n);
  const lapack_int info = lapack.dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, work.data(), n, re.data(), im.data(),
                                       nullptr, 1, nullptr, 1);
  if (info != 0) {
    throw NumericalError(fmt::format("dense eigenvalues ({} states): LAPACK dgeev returned {} ({})", n, info,
                                     info > 0 ? "the QR iteration did not converge" : "an invalid argument"));
  }
  Eigen::VectorXcd out(n);
  for (lapack_int i = 0; i < n; ++i) out(i) = {re(i), im(i)};
  return out;
}

}  // namespace pdeode::numerics
