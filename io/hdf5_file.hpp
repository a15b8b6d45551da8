#pragma once
// A thin RAII layer over the HDF5 C API: just what the run files need (groups, scalar and string
// attributes, chunked gzip datasets, extendible 1D series). Errors throw with the file and path.
#include <hdf5.h>

#include <cstdint>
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
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

class File {
 public:
  enum Mode { Create, ReadWrite, ReadOnly };
  File(const std::string& path, Mode mode);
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
  void writeReal(const std::string& path, const std::vector<double>& data, std::size_t cols = 1);
  void writeUInt32(const std::string& path, const std::vector<std::uint32_t>& data);
  void writeUInt64(const std::string& path, const std::vector<std::uint64_t>& data);
  std::vector<double> readReal(const std::string& path) const;
  std::vector<std::uint64_t> readUInt64(const std::string& path) const;
  // Extendible 1D series: created empty on first append, then grown.
  void appendReal(const std::string& path, double v);
  std::size_t length(const std::string& path) const;
  std::vector<std::string> children(const std::string& group) const;

 private:
  [[noreturn]] void fail(const std::string& what, const std::string& object) const;
  void writeScalarAttribute(const std::string& object, const std::string& name, hid_t file_type,
                            hid_t mem_type, const void* data);
  void writeTyped(const std::string& path, hid_t mem_type, hid_t file_type, const void* data,
                  std::size_t rows, std::size_t cols);
  std::string path_;
  Handle file_;
};

}  // namespace rods::h5
