#include "talus/io/pvd_writer.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "talus/core/error.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::io {

namespace {

// Shortest text that reads back to the same double.
std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string xml_unescape(std::string_view s) {
  static constexpr std::pair<std::string_view, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (size_t i = 0; i < s.size();) {
    bool done = false;
    if (s[i] == '&') {
      for (const auto& [ent, c] : kEntities) {
        if (s.substr(i, ent.size()) == ent) {
          out += c;
          i += ent.size();
          done = true;
          break;
        }
      }
    }
    if (!done) out += s[i++];
  }
  return out;
}

// Sets `value` to attribute `name` of the tag text `tag`; false when it is absent.
bool attribute(std::string_view tag, std::string_view name, std::string& value) {
  size_t pos = 0;
  while ((pos = tag.find(name, pos)) != std::string_view::npos) {
    const bool starts = pos > 0 && (tag[pos - 1] == ' ' || tag[pos - 1] == '\t' ||
                                    tag[pos - 1] == '\n' || tag[pos - 1] == '\r');
    size_t q = pos + name.size();
    while (q < tag.size() && (tag[q] == ' ' || tag[q] == '\t' || tag[q] == '\n')) ++q;
    if (starts && q < tag.size() && tag[q] == '=') {
      ++q;
      while (q < tag.size() && (tag[q] == ' ' || tag[q] == '\t' || tag[q] == '\n')) ++q;
      if (q < tag.size() && (tag[q] == '"' || tag[q] == '\'')) {
        const char quote = tag[q];
        const size_t end = tag.find(quote, q + 1);
        if (end == std::string_view::npos) return false;
        value = xml_unescape(tag.substr(q + 1, end - q - 1));
        return true;
      }
      return false;
    }
    pos += name.size();
  }
  return false;
}

}  // namespace

PvdWriter::PvdWriter(std::string dir, std::string basename)
    : dir_(std::move(dir)), basename_(std::move(basename)) {}

std::string PvdWriter::path() const {
  return (std::filesystem::path(dir_) / (basename_ + ".pvd")).string();
}

void PvdWriter::add(double time, const std::string& vtu_filename_relative) {
  if (!std::isfinite(time))
    throw std::logic_error("PvdWriter::add: time is not finite for " + vtu_filename_relative);
  if (!entries_.empty()) {
    const auto& [last_t, last_f] = entries_.back();
    if (time == last_t && vtu_filename_relative == last_f) {
      rewrite();
      return;
    }
    if (!(time > last_t))
      throw std::logic_error("PvdWriter::add: time " + shortest(time) + " s of '" +
                             vtu_filename_relative + "' does not follow " + shortest(last_t) +
                             " s of '" + last_f + "' (call truncate_after on restart)");
  }
  entries_.emplace_back(time, vtu_filename_relative);
  try {
    rewrite();
  } catch (...) {
    entries_.pop_back();  // the entries stay those of the file on disk
    throw;
  }
}

bool PvdWriter::load_existing() {
  entries_.clear();
  const std::string p = path();
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) return false;
  const std::string text = read_file(p);
  if (text.find("<VTKFile") == std::string::npos || text.find("Collection") == std::string::npos)
    throw IoError("'" + p + "' is not a VTK collection (.pvd) file");

  std::vector<std::pair<double, std::string>> loaded;
  size_t pos = 0;
  while ((pos = text.find("<DataSet", pos)) != std::string::npos) {
    const size_t end = text.find('>', pos);
    if (end == std::string::npos) throw IoError("'" + p + "': unterminated <DataSet> element");
    const std::string_view tag(text.data() + pos, end - pos);
    std::string t, f;
    if (!attribute(tag, "timestep", t) || !attribute(tag, "file", f))
      throw IoError("'" + p + "': <DataSet> without timestep or file attribute");
    double time = 0.0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), time);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(time))
      throw IoError("'" + p + "': bad timestep \"" + t + "\"");
    if (!loaded.empty() && !(time > loaded.back().first))
      throw IoError("'" + p + "': timestep " + t + " does not increase");
    loaded.emplace_back(time, f);
    pos = end;
  }
  entries_ = std::move(loaded);
  return true;
}

void PvdWriter::truncate_after(double time) {
  std::erase_if(entries_, [time](const auto& e) { return e.first > time; });
  rewrite();
}

void PvdWriter::rewrite() const {
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"";
  out += std::endian::native == std::endian::big ? "BigEndian" : "LittleEndian";
  out += "\" header_type=\"UInt64\">\n";
  out += "  <Collection>\n";
  for (const auto& [t, f] : entries_)
    out += "    <DataSet timestep=\"" + shortest(t) + "\" group=\"\" part=\"0\" file=\"" +
           xml_escape(f) + "\"/>\n";
  out += "  </Collection>\n";
  out += "</VTKFile>\n";
  write_file_atomic(path(), out);
}

}  // namespace talus::io
