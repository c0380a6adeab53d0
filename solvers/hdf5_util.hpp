#pragma once
// Internal to taxi_solvers: a thin RAII layer over the HDF5 C API, shared by the result-file and
// measured-data readers and writers. Include only from solvers/*.cpp (it needs <hdf5.h>).
//
// Error reporting: every function throws std::runtime_error "<context><field>: <problem>", where
// the caller's context names the file (and the test), and field is the HDF5 path of the attribute
// or dataset relative to the object it lives on. Where HDF5 itself failed, its innermost error
// message is appended.
#include <hdf5.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace taxi::solvers::h5 {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) noexcept : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept;
  ~Handle() { (void)close(); }

  hid_t get() const noexcept { return id_; }
  bool valid() const noexcept { return id_ >= 0; }
  // Closes now and reports HDF5's status (negative on failure); the handle is empty afterwards.
  herr_t close() noexcept;

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// Turns off HDF5's automatic printing of error stacks for its lifetime (the library reports errors
// by exception instead); restores the previous handler afterwards.
class QuietErrors {
 public:
  QuietErrors() noexcept;
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The innermost message on HDF5's default error stack ("" when the stack is empty).
std::string last_error();

[[noreturn]] void fail(const std::string& context, const std::string& field,
                       const std::string& problem);
// As fail(), with HDF5's last error message appended.
[[noreturn]] void fail_hdf5(const std::string& context, const std::string& field,
                            const std::string& problem);

// ---- files and groups ------------------------------------------------------------------------
// A new file (fails if it exists); links and attributes of the root group keep creation order.
Handle create_file(const std::filesystem::path& path, const std::string& context);
Handle open_file_read(const std::filesystem::path& path, const std::string& context);
// Closes the file and throws if HDF5 cannot flush and close it.
void close_file(Handle& file, const std::string& context);
// A new group whose links and attributes keep their creation order (h5py iterates in that order).
Handle open_root(hid_t file, const std::string& context);
Handle create_group(hid_t loc, const std::string& name, const std::string& context);
Handle open_group(hid_t loc, const std::string& name, const std::string& context);
Handle open_dataset(hid_t loc, const std::string& name, const std::string& context);

enum class ObjectKind { missing, group, dataset, other };
// What the link `name` of loc leads to (missing when there is no such link).
ObjectKind object_kind(hid_t loc, const std::string& name);
bool has_attribute(hid_t obj, const std::string& name);
// Link names of a group: in creation order where the group tracks it, otherwise by name.
std::vector<std::string> member_names(hid_t group, const std::string& context,
                                      const std::string& field);
// Attribute names of a group: in creation order where tracked, otherwise by name.
std::vector<std::string> attribute_names(hid_t group, const std::string& context,
                                         const std::string& field);

// ---- writing ---------------------------------------------------------------------------------
// Scalar variable-length UTF-8 string attribute.
void write_string_attribute(hid_t obj, const std::string& name, const std::string& value,
                            const std::string& context);
// Scalar 32-bit little-endian integer attribute.
void write_int_attribute(hid_t obj, const std::string& name, int value,
                         const std::string& context);
// Scalar IEEE float64 attribute.
void write_double_attribute(hid_t obj, const std::string& name, double value,
                            const std::string& context);
// Scalar variable-length UTF-8 string dataset.
void write_string_dataset(hid_t loc, const std::string& name, const std::string& value,
                          const std::string& context);
// float64 dataset of the given dims, row-major data. compress: chunked, shuffle + deflate.
// Returns the open dataset so callers can attach attributes.
Handle write_double_dataset(hid_t loc, const std::string& name, const double* data,
                            const std::vector<hsize_t>& dims, bool compress,
                            const std::string& context);

// ---- reading ---------------------------------------------------------------------------------
// Reads a single string (variable-length or fixed-length, ASCII or UTF-8, scalar or one-element).
std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& context,
                                  const std::string& field);
std::optional<std::string> read_optional_string_attribute(hid_t obj, const std::string& name,
                                                          const std::string& context,
                                                          const std::string& field);
// Reads a single number of any HDF5 integer or float type, converted to double.
double read_double_attribute(hid_t obj, const std::string& name, const std::string& context,
                             const std::string& field);
// Reads a single integer of any HDF5 integer width (or an integral float).
long long read_integer_attribute(hid_t obj, const std::string& name, const std::string& context,
                                 const std::string& field);
// A scalar string dataset (variable- or fixed-length).
std::string read_string_dataset(hid_t loc, const std::string& name, const std::string& context,
                                const std::string& field);

struct DoubleArray {
  std::vector<hsize_t> dims;
  std::vector<double> values;  // row-major
};
// Any integer or float dataset, converted to double.
DoubleArray read_double_dataset(hid_t loc, const std::string& name, const std::string& context,
                                const std::string& field);

// ---- text encodings of list attributes ---------------------------------------------------------
// "a,b,c" (no spaces added).
std::string join_list(const std::vector<std::string>& items);
// Splits at ',' and trims blanks around each item; "" gives an empty list. Empty items are kept
// (callers reject them).
std::vector<std::string> split_list(const std::string& text);
// Shortest decimal text that reads back to the same double (std::to_chars).
std::string format_double(double value);
std::string join_doubles(const std::vector<double>& values);
// Parses a comma-separated list of numbers; throws std::invalid_argument naming the bad item.
std::vector<double> parse_doubles(const std::string& text);

}  // namespace taxi::solvers::h5
