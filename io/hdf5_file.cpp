#include "hdf5_file.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace rods::h5 {

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

namespace {
std::atomic<bool> write_failed{false};
}  // namespace

bool writeFailed() { return write_failed.load(); }

namespace {
// After a close that failed (a full disk), HDF5's own shutdown at exit closes the file again and
// crashes inside the half-written state (H5F__close_cb, HDF5 1.10). So the library's shutdown is
// ours: the usual H5close at exit, skipped once a write has failed (every file of rods is closed
// by then, and the data that matters is in files replaced only when complete).
extern "C" void closeLibraryUnlessWriteFailed() {
  if (!write_failed.load()) H5close();
}

// HDF5 prints its error stack to stderr by default; we report errors ourselves.
struct LibrarySetup {
  LibrarySetup() {
    H5dont_atexit();  // before anything initialises the library
    H5open();
    std::atexit(closeLibraryUnlessWriteFailed);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const LibrarySetup library_setup;
}  // namespace

File::File(const std::string& path, Mode mode) : path_(path) {
  hid_t id = -1;
  if (mode == Create) {
    // Space freed in the file (a series chunk that grew and moved) is never reused. With reuse,
    // the next column's new chunk took the old chunk's bytes while the index on disk, written
    // only at the flush, still pointed at them: a kill in between left that column unreadable.
    // Now a killed run's file stays readable as of its last flush. The cost is the freed space:
    // at most a chunk (8 kB) per series column per flush.
    Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    if (fcpl.get() < 0 || H5Pset_file_space_strategy(fcpl.get(), H5F_FSPACE_STRATEGY_NONE, 0, 1) < 0)
      fail("cannot set the file space strategy of", "");
    id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT);
  } else id = H5Fopen(path.c_str(), mode == ReadWrite ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) fail(mode == Create ? "cannot create" : "cannot open (missing or not HDF5)", "");
  file_ = Handle(id, H5Fclose);
}

void File::fail(const std::string& what, const std::string& object) const {
  throw std::runtime_error("HDF5 file '" + path_ + "': " + what + (object.empty() ? "" : " '" + object + "'"));
}

void File::failWrite(const std::string& what, const std::string& object) const {
  write_failed = true;
  throw WriteError("HDF5 file '" + path_ + "': " + what + " (disk full or not writable?)" +
                   (object.empty() ? "" : " '" + object + "'"));
}

void File::flush() {
  if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) failWrite("flush failed", "");
}

File::~File() {
  if (file_.valid() && H5Fclose(file_.release()) < 0) write_failed = true;
}

void File::close() {
  if (!file_.valid()) return;
  const hid_t id = file_.release();
  if (H5Fclose(id) < 0) failWrite("close failed: buffered data may be lost", "");
}

bool File::exists(const std::string& p) const {
  if (p == "/") return true;
  // Check each prefix: H5Lexists fails on a missing intermediate group.
  std::size_t pos = 0;
  while ((pos = p.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file_.get(), p.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file_.get(), p.c_str(), H5P_DEFAULT) > 0;
}

void File::createGroup(const std::string& g) {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle grp(H5Gcreate2(file_.get(), g.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!grp.valid()) failWrite("cannot create group", g);
}

namespace {
Handle openObject(hid_t file, const std::string& p) {
  return Handle(H5Oopen(file, p.c_str(), H5P_DEFAULT), H5Oclose);
}
}  // namespace

void File::writeScalarAttribute(const std::string& obj, const std::string& name, hid_t file_type,
                                hid_t mem_type, const void* data) {
  Handle o = openObject(file_.get(), obj);
  if (!o.valid()) fail("no object", obj);
  if (H5Aexists(o.get(), name.c_str()) > 0) H5Adelete(o.get(), name.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(o.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), mem_type, data) < 0) failWrite("cannot write attribute " + name, obj);
}

void File::setAttribute(const std::string& obj, const std::string& name, double v) {
  writeScalarAttribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v);
}

void File::setAttribute(const std::string& obj, const std::string& name, std::int64_t v) {
  writeScalarAttribute(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v);
}

void File::setAttribute(const std::string& obj, const std::string& name, const std::string& v) {
  // Variable-length UTF-8, so that h5py reads a str (not bytes).
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const char* data = v.c_str();
  writeScalarAttribute(obj, name, type.get(), type.get(), &data);
}

double File::attributeReal(const std::string& obj, const std::string& name) const {
  double v = 0;
  Handle a(H5Aopen_by_name(file_.get(), obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0) fail("no attribute " + name, obj);
  return v;
}

std::int64_t File::attributeInt(const std::string& obj, const std::string& name) const {
  std::int64_t v = 0;
  Handle a(H5Aopen_by_name(file_.get(), obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0) fail("no attribute " + name, obj);
  return v;
}

std::string File::attributeText(const std::string& obj, const std::string& name) const {
  Handle a(H5Aopen_by_name(file_.get(), obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) fail("no attribute " + name, obj);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tis_variable_str(type.get()) > 0) {
    char* data = nullptr;
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    if (H5Aread(a.get(), mem.get(), &data) < 0 || !data) fail("cannot read attribute " + name, obj);
    std::string s(data);
    H5free_memory(data);
    return s;
  }
  std::string s(H5Tget_size(type.get()), '\0');
  if (H5Aread(a.get(), type.get(), s.data()) < 0) fail("cannot read attribute " + name, obj);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

void File::writeTyped(const std::string& p, hid_t mem_type, hid_t file_type, const void* data,
                      std::size_t rows, std::size_t cols, Layout layout) {
  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {rows, cols};
  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (rows > 0 && layout == Layout::Compressed) {
    const hsize_t chunk[2] = {std::min<hsize_t>(rows, 65536), cols};
    H5Pset_chunk(dcpl.get(), rank, chunk);
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), 4);
  }
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  if (exists(p)) H5Ldelete(file_.get(), p.c_str(), H5P_DEFAULT);
  Handle ds(H5Dcreate2(file_.get(), p.c_str(), file_type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) failWrite("cannot create dataset", p);
  if (rows > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    failWrite("cannot write dataset", p);
}

void File::readTyped(const std::string& p, hid_t mem_type, void* data, std::size_t count) const {
  Handle ds(H5Dopen2(file_.get(), p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail("no dataset", p);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0 || static_cast<std::size_t>(n) != count)
    fail("holds " + std::to_string(n) + " values where " + std::to_string(count) + " were expected in", p);
  if (count > 0 && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail("cannot read", p);
}

void File::remove(const std::string& p) {
  if (H5Ldelete(file_.get(), p.c_str(), H5P_DEFAULT) < 0) failWrite("cannot delete", p);
}

// Copied with plain reads and writes rather than H5Ocopy: HDF5 1.10's H5Ocopy can crash when a
// write inside it fails (a full disk), and a write error must be an exception, never a crash.
void File::copyFrom(const File& source, const std::string& p) {
  H5O_info_t info;
  if (H5Oget_info_by_name2(source.id(), p.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0)
    source.fail("no object", p);
  if (info.type == H5O_TYPE_GROUP) {
    if (p != "/" && !exists(p)) createGroup(p);
    copyAttributesFrom(source, p);
    for (const std::string& child : source.children(p)) copyFrom(source, (p == "/" ? "" : p) + "/" + child);
    return;
  }
  if (info.type != H5O_TYPE_DATASET) source.fail("cannot copy (neither group nor dataset)", p);
  Handle from(H5Dopen2(source.id(), p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!from.valid()) source.fail("no dataset", p);
  Handle type(H5Dget_type(from.get()), H5Tclose);
  Handle space(H5Dget_space(from.get()), H5Sclose);
  Handle dcpl(H5Dget_create_plist(from.get()), H5Pclose);  // layout, chunks and filters as they were
  if (H5Tdetect_class(type.get(), H5T_VLEN) > 0 || H5Tis_variable_str(type.get()) > 0)
    fail("cannot copy a variable-length dataset", p);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<unsigned char> buf(static_cast<std::size_t>(std::max<hssize_t>(n, 0)) * H5Tget_size(type.get()) + 1);
  if (n > 0 && H5Dread(from.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    source.fail("cannot read", p);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle to(H5Dcreate2(file_.get(), p.c_str(), type.get(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!to.valid()) failWrite("cannot create dataset", p);
  if (n > 0 && H5Dwrite(to.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    failWrite("cannot write dataset", p);
  to.reset();
  copyAttributesFrom(source, p);
}

void File::copyAttributesFrom(const File& source, const std::string& object) {
  Handle from = openObject(source.id(), object);
  if (!from.valid()) source.fail("no object", object);
  H5O_info_t info;
  if (H5Oget_info2(from.get(), &info, H5O_INFO_NUM_ATTRS) < 0) source.fail("cannot list attributes of", object);
  Handle to = openObject(file_.get(), object);
  if (!to.valid()) fail("no object", object);
  for (hsize_t k = 0; k < info.num_attrs; ++k) {
    Handle a(H5Aopen_by_idx(from.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.valid()) source.fail("cannot open an attribute of", object);
    std::string name(static_cast<std::size_t>(std::max<ssize_t>(0, H5Aget_name(a.get(), 0, nullptr))), '\0');
    H5Aget_name(a.get(), name.size() + 1, name.data());
    Handle type(H5Aget_type(a.get()), H5Tclose);
    Handle space(H5Aget_space(a.get()), H5Sclose);
    Handle mem(H5Tget_native_type(type.get(), H5T_DIR_ASCEND), H5Tclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    std::vector<unsigned char> buf(static_cast<std::size_t>(std::max<hssize_t>(n, 1)) * H5Tget_size(mem.get()));
    if (H5Aread(a.get(), mem.get(), buf.data()) < 0) source.fail("cannot read attribute " + name, object);
    if (H5Aexists(to.get(), name.c_str()) > 0) H5Adelete(to.get(), name.c_str());
    Handle b(H5Acreate2(to.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const bool ok = b.valid() && H5Awrite(b.get(), mem.get(), buf.data()) >= 0;
    if (H5Tdetect_class(mem.get(), H5T_VLEN) > 0 || H5Tis_variable_str(mem.get()) > 0)
      H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, buf.data());
    if (!ok) failWrite("cannot write attribute " + name, object);
  }
}

void File::appendReal(const std::string& p, const std::vector<double>& values) {
  if (values.empty()) return;
  if (!exists(p)) {
    const hsize_t dims[1] = {0}, maxdims[1] = {H5S_UNLIMITED}, chunk[1] = {1024};
    Handle space(H5Screate_simple(1, dims, maxdims), H5Sclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(dcpl.get(), 1, chunk);
    H5Pset_deflate(dcpl.get(), 4);
    Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(lcpl.get(), 1);
    Handle ds(H5Dcreate2(file_.get(), p.c_str(), H5T_IEEE_F64LE, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
    if (!ds.valid()) failWrite("cannot create series", p);
  }
  Handle ds(H5Dopen2(file_.get(), p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail("cannot open series", p);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  const hsize_t new_size[1] = {n + values.size()};
  if (H5Dset_extent(ds.get(), new_size) < 0) failWrite("cannot extend series", p);
  Handle fspace(H5Dget_space(ds.get()), H5Sclose);
  const hsize_t start[1] = {n}, count[1] = {values.size()};
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  Handle mspace(H5Screate_simple(1, count, nullptr), H5Sclose);
  if (H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, values.data()) < 0)
    failWrite("cannot append to series", p);
}

std::size_t File::length(const std::string& p) const {
  Handle ds(H5Dopen2(file_.get(), p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail("no dataset", p);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  return static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get()));
}

std::vector<std::string> File::children(const std::string& g) const {
  std::vector<std::string> names;
  Handle grp(H5Gopen2(file_.get(), g.c_str(), H5P_DEFAULT), H5Gclose);
  if (!grp.valid()) fail("no group", g);
  H5Literate(grp.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
              [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
                static_cast<std::vector<std::string>*>(out)->push_back(name);
                return 0;
              },
              &names);
  return names;
}

}  // namespace rods::h5
