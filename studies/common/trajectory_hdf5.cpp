#include "studies/common/trajectory_hdf5.h"

#include <hdf5.h>

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "lib/network/state_layout.h"
#include "studies/common/output_dir.h"
#include "studies/common/trajectory_writer.h"

namespace concord {

namespace {

constexpr const char* kSchema = "concord.trajectory/1";

// A failed HDF5 call: what concord asked (what()) and why HDF5 says it failed (reason: the
// innermost message of its error stack, the OS's own where the failure was a system call's).
class Hdf5Failure : public std::runtime_error {
 public:
  Hdf5Failure(const std::string& step, std::string reason)
      : std::runtime_error("HDF5: cannot " + step + ": " + reason), step_(step), reason_(std::move(reason)) {}
  const std::string& step() const { return step_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string step_, reason_;
};

herr_t Innermost(unsigned n, const H5E_error2_t* e, void* out) {
  if (n == 0 && e && e->desc) *static_cast<std::string*>(out) = e->desc;
  return 0;
}

// Read at once: the next HDF5 call clears the stack. The sec2 driver words a failed write(2) as
// "file write failed: ..., errno = 27, error message = 'File too large', ...": its reason is the
// part in quotes.
std::string Hdf5Reason() {
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, Innermost, &desc);
  const std::string key = "error message = '";
  const auto at = desc.find(key);
  if (at != std::string::npos) {
    const auto end = desc.find('\'', at + key.size());
    if (end != std::string::npos) return desc.substr(at + key.size(), end - at - key.size());
  }
  return desc.empty() ? std::string("HDF5 gave no reason") : desc;
}

[[noreturn]] void Fail(const std::string& what) { throw Hdf5Failure(what, Hdf5Reason()); }

// HDF5 1.10 closes the files still open when the process exits; a file whose close failed (a
// full disk) is closed a second time there and crashes the process (SIGSEGV in H5F__close_cb,
// after concord reported the error). A file concord writes is always closed by the writer, or
// abandoned in a temporary folder that is removed, so the library's exit routine is not needed.
// H5dont_atexit takes effect only before the library's first call, hence this first.
void KeepHdf5FromClosingAtExit() {
  static const bool once = [] {
    H5dont_atexit();
    return true;
  }();
  (void)once;
}

// An HDF5 identifier closed when it goes out of scope.
class Id {
 public:
  Id(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id < 0) Fail(what);
  }
  ~Id() {
    if (id_ >= 0) close_(id_);
  }
  Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id_; }
  herr_t Close() {
    const herr_t s = close_(id_);
    id_ = -1;
    return s;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void H5Check(herr_t status, const std::string& what) {
  if (status < 0) Fail(what);
}

Id StringType() {
  Id t(H5Tcopy(H5T_C_S1), H5Tclose, "make a string type");
  H5Check(H5Tset_size(t, H5T_VARIABLE), "make a string type");
  H5Check(H5Tset_cset(t, H5T_CSET_UTF8), "make a string type");
  return t;
}

void WriteStrings(hid_t object, const char* name, const std::vector<std::string>& v) {
  const hsize_t n = v.size();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose, "make a space");
  Id type = StringType();
  Id attr(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
          std::string("create attribute ") + name);
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  if (p.empty()) return;  // an empty attribute (law none: no adaptive states); H5Awrite refuses a null buffer
  H5Check(H5Awrite(attr, type, p.data()), std::string("write attribute ") + name);
}

void WriteString(hid_t object, const char* name, const std::string& v) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose, "make a space");
  Id type = StringType();
  Id attr(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
          std::string("create attribute ") + name);
  const char* p = v.c_str();
  H5Check(H5Awrite(attr, type, &p), std::string("write attribute ") + name);
}

void WriteInts(hid_t object, const char* name, const std::vector<int>& v) {
  const hsize_t n = v.size();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose, "make a space");
  Id attr(H5Acreate2(object, name, H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
          std::string("create attribute ") + name);
  H5Check(H5Awrite(attr, H5T_NATIVE_INT, v.data()), std::string("write attribute ") + name);
}

// /t, /x, /u: float64, samples (extendible) x columns, chunked by whole blocks of rows so that
// each block written covers its chunks.
// Every failure while writing (a full disk, a file size limit) is an IoError naming the file with
// HDF5's reason, after the file is closed: an HDF5 file left open is closed again by the library
// at exit, which then crashes on the failed file (HDF5 1.10).
class Hdf5Writer final : public TrajectoryWriter {
 public:
  Hdf5Writer(const std::filesystem::path& file, const Scenario& s) : path_(file), s_(s) {}
  ~Hdf5Writer() override {
    try {
      Finish();
    } catch (const std::exception&) {
    }
  }

  void Begin(const SimulationResult& r) override {
    Guarded([&] { Open(r); });
  }

  void Sample(double t, const double* y, const double* u, const double*) override {
    if (k_++ % s_.output.decimate != 0) return;
    if (file_ < 0) return;  // abandoned after a failure
    bt_.push_back(t);
    for (int k = 0; k < c_.n; ++k) bx_.push_back(y[layout_.Leader(k)]);
    for (int i : c_.robots)
      for (int k = 0; k < c_.n; ++k) bx_.push_back(y[layout_.Robot(i, k)]);
    for (int i : c_.robots)
      for (int a = 0; a < c_.na; ++a) bx_.push_back(y[layout_.Adaptive(i, a)]);
    for (int i : c_.robots)
      for (int k = 0; k < c_.m; ++k) bu_.push_back(u[(i - 1) * c_.m + k]);
    if (bt_.size() == rows_) Guarded([&] { WriteBlock(); });
  }

  void Finish() override {
    if (file_ < 0) return;
    Guarded([&] {
      WriteBlock();
      CloseDatasets();
      const herr_t closed = H5Fclose(file_);
      if (closed < 0) {
        const std::string reason = Hdf5Reason();
        file_ = -1;
        throw Hdf5Failure("close the file", reason);
      }
      file_ = -1;
    });
  }

 private:
  template <class F>
  void Guarded(F&& f) {
    try {
      f();
    } catch (const Hdf5Failure& e) {
      Abandon();
      throw IoError("cannot write", path_.string(), e.reason() + " (HDF5 could not " + e.step() + ")");
    }
  }

  void Open(const SimulationResult& r) {
    c_ = ColumnsOf(s_, r);
    layout_ = StateLayoutOf(r);
    KeepHdf5FromClosingAtExit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors come back as exceptions
    Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "make file properties");
    // Attributes above 64 KiB (the column names of large runs) need the 1.8 format.
    H5Check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST), "set the format version");
    // Closing the file closes whatever is still open in it (an abandoned file is closed whole).
    H5Check(H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG), "set the close degree");
    file_ = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    if (file_ < 0) Fail("create the file");
    const std::vector<std::string> xc = c_.StateColumns(), uc = c_.InputColumns();
    nx_ = xc.size();
    nu_ = uc.size();
    rows_ = std::clamp<std::size_t>((1 << 20) / (8 * std::max(nx_, nu_)), 16, 1024);
    t_ = Create("t", 0);
    x_ = Create("x", nx_);
    u_ = Create("u", nu_);
    WriteString(t_, "units", "s");
    WriteStrings(x_, "columns", xc);
    WriteStrings(u_, "columns", uc);
    WriteString(file_, "schema", kSchema);
    WriteInts(file_, "robots", c_.robots);
    WriteStrings(file_, "adaptive_names", c_.adaptive_names);
    WriteString(file_, "layout",
                "t[k]: time of sample k, s; x[k, :]: the leader's state, then each recorded robot's "
                "state, then each recorded robot's adaptive states; u[k, :]: each recorded robot's "
                "input; column names in the datasets' 'columns' attributes");
    WriteScenario();
    bt_.reserve(rows_);
    bx_.reserve(rows_ * nx_);
    bu_.reserve(rows_ * nu_);
  }

  void CloseDatasets() {
    for (hid_t* d : {&t_, &x_, &u_}) {
      if (*d >= 0) H5Dclose(*d);
      *d = -1;
    }
  }

  // After a failure: close what is open, ignoring further errors (the temporary folder that
  // holds the file is removed by OutputDir).
  void Abandon() {
    CloseDatasets();
    if (file_ >= 0) H5Fclose(file_);
    file_ = -1;
    bt_.clear();
    bx_.clear();
    bu_.clear();
  }

 private:
  hid_t Create(const char* name, std::size_t cols) {
    const int rank = cols ? 2 : 1;
    const hsize_t dims[2] = {0, cols}, max[2] = {H5S_UNLIMITED, cols};
    const hsize_t chunk[2] = {rows_, std::min<hsize_t>(std::max<std::size_t>(cols, 1), 1 << 13)};
    Id space(H5Screate_simple(rank, dims, max), H5Sclose, "make a space");
    Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "make dataset properties");
    H5Check(H5Pset_chunk(dcpl, rank, chunk), std::string("chunk /") + name);
    const hid_t d = H5Dcreate2(file_, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (d < 0) Fail(std::string("create /") + name);
    return d;
  }

  void WriteScenario() {
    const std::string json = ToJson(s_).dump();
    Id type = StringType();
    Id space(H5Screate(H5S_SCALAR), H5Sclose, "make a space");
    Id d(H5Dcreate2(file_, "scenario", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
         "create /scenario");
    const char* p = json.c_str();
    H5Check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "write /scenario");
  }

  void Append(hid_t d, std::size_t cols, const std::vector<double>& rows) {
    const int rank = cols ? 2 : 1;
    const hsize_t n = bt_.size();
    const hsize_t dims[2] = {written_ + n, cols}, start[2] = {written_, 0}, count[2] = {n, cols};
    H5Check(H5Dset_extent(d, dims), "extend a dataset");
    Id file_space(H5Dget_space(d), H5Sclose, "get a space");
    H5Check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr), "select rows");
    Id memory(H5Screate_simple(rank, count, nullptr), H5Sclose, "make a space");
    H5Check(H5Dwrite(d, H5T_NATIVE_DOUBLE, memory, file_space, H5P_DEFAULT, rows.data()), "write rows");
  }

  void WriteBlock() {
    if (bt_.empty()) return;
    Append(t_, 0, bt_);
    Append(x_, nx_, bx_);
    Append(u_, nu_, bu_);
    written_ += bt_.size();
    bt_.clear();
    bx_.clear();
    bu_.clear();
  }

  std::filesystem::path path_;
  const Scenario& s_;
  TrajectoryColumns c_;
  StateLayout layout_{0, 0, 0};
  hid_t file_ = -1, t_ = -1, x_ = -1, u_ = -1;
  std::size_t nx_ = 0, nu_ = 0, rows_ = 16;
  hsize_t written_ = 0;
  std::vector<double> bt_, bx_, bu_;  // the block of rows not yet written
  long k_ = 0;
};

std::vector<std::string> ReadStrings(hid_t object, const char* name) {
  Id attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, std::string("open attribute ") + name);
  Id space(H5Aget_space(attr), H5Sclose, "get a space");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  Id type = StringType();
  std::vector<char*> p(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  H5Check(H5Aread(attr, type, p.data()), std::string("read attribute ") + name);
  std::vector<std::string> out(p.begin(), p.end());
  H5Dvlen_reclaim(type, space, H5P_DEFAULT, p.data());
  return out;
}

std::vector<double> ReadDoubles(hid_t file, const char* name) {
  Id d(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose, std::string("open /") + name);
  Id space(H5Dget_space(d), H5Sclose, "get a space");
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  H5Check(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), std::string("read /") + name);
  return v;
}

}  // namespace

std::unique_ptr<TrajectoryWriter> MakeHdf5Writer(const std::filesystem::path& file, const Scenario& s) {
  return std::make_unique<Hdf5Writer>(file, s);
}

Hdf5Trajectory ReadHdf5Trajectory(const std::filesystem::path& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + file.string());
  Hdf5Trajectory out;
  out.t = ReadDoubles(f, "t");
  out.x = ReadDoubles(f, "x");
  out.u = ReadDoubles(f, "u");
  {
    Id x(H5Dopen2(f, "x", H5P_DEFAULT), H5Dclose, "open /x");
    out.x_columns = ReadStrings(x, "columns");
    Id u(H5Dopen2(f, "u", H5P_DEFAULT), H5Dclose, "open /u");
    out.u_columns = ReadStrings(u, "columns");
  }
  {
    Id attr(H5Aopen(f, "robots", H5P_DEFAULT), H5Aclose, "open attribute robots");
    Id space(H5Aget_space(attr), H5Sclose, "get a space");
    out.robots.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    H5Check(H5Aread(attr, H5T_NATIVE_INT, out.robots.data()), "read attribute robots");
  }
  Id type = StringType();
  {
    Id attr(H5Aopen(f, "schema", H5P_DEFAULT), H5Aclose, "open attribute schema");
    Id space(H5Aget_space(attr), H5Sclose, "get a space");
    char* p = nullptr;
    H5Check(H5Aread(attr, type, &p), "read attribute schema");
    out.schema = p ? p : "";
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, &p);
  }
  Id d(H5Dopen2(f, "scenario", H5P_DEFAULT), H5Dclose, "open /scenario");
  Id space(H5Dget_space(d), H5Sclose, "get a space");
  char* p = nullptr;
  H5Check(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "read /scenario");
  out.scenario_json = p ? p : "";
  H5Dvlen_reclaim(type, space, H5P_DEFAULT, &p);
  return out;
}

}  // namespace concord
