// Parsing JSON that other people wrote (glTF, scene JSON): one-line errors naming the file, a
// nesting limit, and duplicate keys refused (nlohmann keeps the last one silently).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace vsd::io {

// Deepest nesting of objects and arrays accepted (docs/limits.md).
inline constexpr size_t kMaxJsonDepth = 256;

// The parsed document, as nlohmann::json or nlohmann::ordered_json (keys in file order); with
// `comments`, /* */ and // comments are allowed. Throws vsd::Error "<path>: malformed JSON at
// line L, column C: ...", "<path>: <element>: duplicate key 'k'" or "<path>: <element>: nested
// deeper than 256 levels".
template <class Json = nlohmann::json>
Json parse_strict_json(const std::string& path, std::string_view text, bool comments = false);

}  // namespace vsd::io
