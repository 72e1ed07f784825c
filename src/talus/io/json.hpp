#pragma once
// A small JSON value for writing the run manifest (run.json): null, bool, integer, number,
// string, array and object (keys kept in insertion order). Writing only; no parser.
//
//   Json run = Json::object();
//   run.set("version", TALUS_VERSION).set("threads", 8);
//   run["derived"].set("n0", 6.54).set("lambda_m2", 1.2e-5);
//   run["warnings"] = Json::array();
//   run["warnings"].push("3 particles left the domain");
//   write_file_atomic(dir + "/run.json", run.dump() + "\n");
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace talus::io {

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;  // null
  Json(std::nullptr_t) {}
  Json(bool b) : v_(b) {}
  template <std::signed_integral T>
  requires(!std::same_as<T, bool>) Json(T i) : v_(static_cast<std::int64_t>(i)) {}
  template <std::unsigned_integral T>
  requires(!std::same_as<T, bool>) Json(T u) : v_(static_cast<std::uint64_t>(u)) {}
  Json(double d) : v_(d) {}
  Json(float f) : v_(static_cast<double>(f)) {}
  Json(const char* s) : v_(std::string(s)) {}
  Json(std::string s) : v_(std::move(s)) {}
  Json(std::string_view s) : v_(std::string(s)) {}
  Json(Array a) : v_(std::move(a)) {}
  template <class T>
  Json(const std::vector<T>& values) : v_(Array(values.begin(), values.end())) {}

  static Json object() { return Json(Object{}); }
  static Json array() { return Json(Array{}); }

  bool is_null() const { return std::holds_alternative<std::monostate>(v_); }
  bool is_object() const { return std::holds_alternative<Object>(v_); }
  bool is_array() const { return std::holds_alternative<Array>(v_); }

  // Object: sets `key` (replacing an existing value in place). A null becomes an object first;
  // any other kind throws std::logic_error. Returns *this for chaining.
  Json& set(std::string_view key, Json value);
  // Object: the value at `key`, inserted as null when absent (null becomes an object first).
  Json& operator[](std::string_view key);
  // Array: appends. A null becomes an array first. Returns *this for chaining.
  Json& push(Json value);
  // Number of elements of an array or members of an object; 0 otherwise.
  size_t size() const;

  // JSON text. indent > 0: pretty with that many spaces per level; indent <= 0: one line.
  // Non-finite numbers are written as null (JSON has no NaN); strings are escaped, with
  // invalid UTF-8 bytes replaced by U+FFFD.
  std::string dump(int indent = 2) const;

 private:
  explicit Json(Object o) : v_(std::move(o)) {}
  void dump_to(std::string& out, int indent, int level) const;

  std::variant<std::monostate, bool, std::int64_t, std::uint64_t, double, std::string, Array,
               Object>
      v_;
};

// JSON string literal of `s`, with the quotes.
std::string json_quote(std::string_view s);

}  // namespace talus::io
