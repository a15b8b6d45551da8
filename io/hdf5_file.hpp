#pragma once
// A thin RAII layer over the HDF5 C API: just what the run files need (groups, scalar and string
// attributes, chunked gzip datasets, extendible 1D series). Errors throw with the file and path.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rods::h5 {

// Owns one HDF5 identifier and closes it with the right H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset();
  // Gives up ownership without closing (the caller closes and checks).
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// How a dataset is stored: chunked + gzip (run files) or contiguous and raw (checkpoints: speed,
// and byte offsets that tools can address).
enum class Layout { Compressed, Contiguous };

// HDF5 memory and file types of the element types used here.
template <class T> hid_t memoryType();
template <class T> hid_t fileType();
template <> inline hid_t memoryType<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t fileType<double>() { return H5T_IEEE_F64LE; }
template <> inline hid_t memoryType<float>() { return H5T_NATIVE_FLOAT; }
template <> inline hid_t fileType<float>() { return H5T_IEEE_F32LE; }
template <> inline hid_t memoryType<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> inline hid_t fileType<std::uint8_t>() { return H5T_STD_U8LE; }
template <> inline hid_t memoryType<std::uint16_t>() { return H5T_NATIVE_UINT16; }
template <> inline hid_t fileType<std::uint16_t>() { return H5T_STD_U16LE; }
template <> inline hid_t memoryType<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> inline hid_t fileType<std::int32_t>() { return H5T_STD_I32LE; }
template <> inline hid_t memoryType<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <> inline hid_t fileType<std::uint32_t>() { return H5T_STD_U32LE; }
template <> inline hid_t memoryType<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <> inline hid_t fileType<std::uint64_t>() { return H5T_STD_U64LE; }

// A write, flush or close that failed (a full disk, a file size limit, a read-only file), as
// opposed to a read of a missing or damaged object (std::runtime_error).
struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Whether any write, flush or close of an HDF5 file failed in this process. After such a failure
// HDF5's own shutdown at exit would touch the half-written state and crash, so it is skipped.
bool writeFailed();

class File {
 public:
  enum Mode { Create, ReadWrite, ReadOnly };
  File(const std::string& path, Mode mode);
  // Closes the file, checking that HDF5 wrote everything it buffered (a full disk often shows
  // only here); throws naming the file. The destructor closes without checking.
  void close();
  ~File();
  File(File&&) = default;
  File& operator=(File&&) = default;
  hid_t id() const { return file_.get(); }
  const std::string& path() const { return path_; }
  void flush();

  bool exists(const std::string& object_path) const;
  void createGroup(const std::string& group_path);
  // Attributes on any object (group or dataset) named by path ("/" for the root).
  void setAttribute(const std::string& object, const std::string& name, double v);
  void setAttribute(const std::string& object, const std::string& name, std::int64_t v);
  void setAttribute(const std::string& object, const std::string& name, const std::string& v);
  double attributeReal(const std::string& object, const std::string& name) const;
  std::int64_t attributeInt(const std::string& object, const std::string& name) const;
  std::string attributeText(const std::string& object, const std::string& name) const;

  // Chunked, gzip-compressed datasets of rows x cols (cols = 1: a 1D dataset).
  void writeReal(const std::string& path, const std::vector<double>& data, std::size_t cols = 1) {
    write(path, data, cols);
  }
  void writeUInt32(const std::string& path, const std::vector<std::uint32_t>& data) { write(path, data); }
  void writeUInt64(const std::string& path, const std::vector<std::uint64_t>& data) { write(path, data); }
  std::vector<double> readReal(const std::string& path) const { return read<double>(path); }
  // Any element type above, rows x cols, either layout.
  template <class T>
  void write(const std::string& path, const std::vector<T>& data, std::size_t cols = 1,
             Layout layout = Layout::Compressed) {
    writeTyped(path, memoryType<T>(), fileType<T>(), data.data(), cols ? data.size() / cols : 0, cols, layout);
  }
  // Reads the whole dataset (converted to T), checking it holds `expected` elements if given.
  template <class T>
  std::vector<T> read(const std::string& path, std::size_t expected = npos) const {
    std::vector<T> out(expected == npos ? length(path) : expected);
    readTyped(path, memoryType<T>(), out.data(), out.size());
    return out;
  }
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  // Deletes a group or dataset (the space is not reclaimed).
  void remove(const std::string& object_path);
  // Extendible 1D series: created empty on first append, then grown.
  void appendReal(const std::string& path, const std::vector<double>& values);
  // Copies a group or dataset (with everything below it) from another file.
  void copyFrom(const File& source, const std::string& object_path);
  // Copies every attribute of `object` in another file onto the same object here.
  void copyAttributesFrom(const File& source, const std::string& object);
  std::size_t length(const std::string& path) const;
  std::vector<std::string> children(const std::string& group) const;

 private:
  [[noreturn]] void fail(const std::string& what, const std::string& object) const;
  [[noreturn]] void failWrite(const std::string& what, const std::string& object) const;
  void writeScalarAttribute(const std::string& object, const std::string& name, hid_t file_type,
                            hid_t mem_type, const void* data);
  void writeTyped(const std::string& path, hid_t mem_type, hid_t file_type, const void* data,
                  std::size_t rows, std::size_t cols, Layout layout = Layout::Compressed);
  void readTyped(const std::string& path, hid_t mem_type, void* data, std::size_t count) const;
  std::string path_;
  Handle file_;
};

}  // namespace rods::h5
