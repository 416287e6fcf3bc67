#include "scene/io/json.hpp"

#include <set>
#include <vector>

#include "scene/io/text.hpp"
#include "vsd/error.hpp"

namespace vsd::io {

nlohmann::json parse_strict_json(const std::string& path, std::string_view text) {
  using Json = nlohmann::json;
  // The containers being parsed, outermost first: where an error is, and each object's keys.
  struct Open {
    bool object;
    std::string key;   // objects: the key being parsed
    size_t index = 0;  // arrays: the element being parsed
    std::set<std::string> keys;
  };
  std::vector<Open> open;
  auto where = [&] {
    std::string w;
    for (size_t i = 0; i + 1 < open.size(); ++i) {
      w += open[i].object ? (w.empty() ? "" : ".") + open[i].key
                          : "[" + std::to_string(open[i].index) + "]";
    }
    return (w.empty() ? std::string("the top level") : w) + ": ";
  };
  auto callback = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        open.push_back({event == Json::parse_event_t::object_start, {}, 0, {}});
        if (open.size() > kMaxJsonDepth) {
          throw Error(path + ": " + where() + "nested deeper than " +
                      std::to_string(kMaxJsonDepth) + " levels");
        }
        break;
      case Json::parse_event_t::key:
        open.back().key = parsed.get<std::string>();
        if (!open.back().keys.insert(open.back().key).second) {
          throw Error(path + ": " + where() + "duplicate key " + quote(open.back().key));
        }
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        open.pop_back();
        [[fallthrough]];  // a finished container is one value of its parent
      case Json::parse_event_t::value:
        if (!open.empty() && !open.back().object) ++open.back().index;
        break;
    }
    return true;
  };
  try {
    return Json::parse(text, callback);
  } catch (const Json::parse_error& e) {
    // nlohmann says "[json.exception.parse_error.101] parse error at line L, column C: reason".
    const std::string what = e.what();
    const size_t at = what.find("at line ");
    throw Error(path + ": malformed JSON " +
                (at != std::string::npos ? what.substr(at) : "at byte " + std::to_string(e.byte)));
  } catch (const Json::exception& e) {
    const std::string what = e.what();
    const size_t end = what.find("] ");
    throw Error(path +
                ": malformed JSON: " + (end != std::string::npos ? what.substr(end + 2) : what));
  }
}

}  // namespace vsd::io
