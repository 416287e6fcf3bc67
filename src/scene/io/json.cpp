#include "scene/io/json.hpp"

#include <set>
#include <vector>

#include "scene/io/text.hpp"
#include "vsd/error.hpp"

namespace vsd::io {

namespace {

// nlohmann's DOM builder, told about every event first: where the parser is, each open object's
// keys. (nlohmann's parse callback would do, but it rescans the enclosing array at the end of
// every object: quadratic in an array of 10^5 nodes.)
template <class Json>
class StrictSax {
 public:
  StrictSax(const std::string& path, Json& root) : path_(path), dom_(root, true) {}

  bool null() { return value(), dom_.null(); }
  bool boolean(bool v) { return value(), dom_.boolean(v); }
  bool number_integer(typename Json::number_integer_t v) { return value(), dom_.number_integer(v); }
  bool number_unsigned(typename Json::number_unsigned_t v) {
    return value(), dom_.number_unsigned(v);
  }
  bool number_float(typename Json::number_float_t v, const std::string& s) {
    return value(), dom_.number_float(v, s);
  }
  bool string(std::string& v) { return value(), dom_.string(v); }
  bool binary(typename Json::binary_t& v) { return value(), dom_.binary(v); }
  bool start_object(size_t n) { return open(true), dom_.start_object(n); }
  bool start_array(size_t n) { return open(false), dom_.start_array(n); }
  bool end_object() { return close(), dom_.end_object(); }
  bool end_array() { return close(), dom_.end_array(); }
  bool key(std::string& k) {
    open_.back().key = k;
    if (!open_.back().keys.insert(k).second) {
      throw Error(path_ + ": " + where() + "duplicate key " + quote(k));
    }
    return dom_.key(k);
  }
  bool parse_error(size_t position, const std::string& token,
                   const nlohmann::detail::exception& e) {
    return dom_.parse_error(position, token, e);  // throws
  }

 private:
  struct Open {
    bool object;
    std::string key;   // objects: the key being parsed
    size_t index = 0;  // arrays: the element being parsed
    std::set<std::string> keys;
  };

  // The element being parsed, "nodes[3].children", for messages.
  std::string where() const {
    std::string w;
    for (size_t i = 0; i + 1 < open_.size(); ++i) {
      if (!open_[i].object) {
        w += "[" + std::to_string(open_[i].index) + "]";
        continue;
      }
      if (!w.empty()) w += '.';
      for (const char c : open_[i].key) w += c >= 0x20 && c < 0x7f ? c : '?';  // one line
    }
    if (w.size() > 80) w = w.substr(0, 40) + "..." + w.substr(w.size() - 30);  // one short line
    return (w.empty() ? std::string("the top level") : w) + ": ";
  }
  void value() {
    if (!open_.empty() && !open_.back().object) ++open_.back().index;
  }
  void open(bool object) {
    open_.push_back({object, {}, 0, {}});
    if (open_.size() > kMaxJsonDepth) {
      throw Error(path_ + ": " + where() + "nested deeper than " + std::to_string(kMaxJsonDepth) +
                  " levels");
    }
  }
  void close() {
    open_.pop_back();
    value();  // a finished container is one value of its parent
  }

  const std::string& path_;
  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::vector<Open> open_;
};

}  // namespace

template <class Json>
Json parse_strict_json(const std::string& path, std::string_view text, bool comments) {
  Json root;
  try {
    StrictSax<Json> sax(path, root);
    Json::sax_parse(text, &sax, nlohmann::detail::input_format_t::json, true, comments);
  } catch (const nlohmann::detail::exception& e) {
    // "[json.exception.parse_error.101] parse error at line L, column C: reason" (a parse error
    // reaches us as the base class), "[json.exception.out_of_range.406] number overflow ...".
    const std::string what = e.what();
    const size_t at = what.find("at line ");
    const size_t end = what.find("] ");
    throw Error(path + ": malformed JSON " +
                (at != std::string::npos    ? what.substr(at)
                 : end != std::string::npos ? ": " + what.substr(end + 2)
                                            : ": " + what));
  }
  return root;
}

template nlohmann::json parse_strict_json(const std::string&, std::string_view, bool);
template nlohmann::ordered_json parse_strict_json(const std::string&, std::string_view, bool);

}  // namespace vsd::io
