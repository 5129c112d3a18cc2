#include "engine/project/json_document.hpp"

#include <algorithm>
#include <new>
#include <vector>

#include "engine/core/error.hpp"

namespace stewart {

namespace {

using nlohmann::json;

// nlohmann's message without its "[json.exception...] parse error at line L, column C: " prefix.
std::string parseErrorDetail(const std::string& what) {
  const auto column = what.find("column ");
  const auto colon = column == std::string::npos ? std::string::npos : what.find(": ", column);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

// A token as quoted in a message: a number of a million digits is shortened.
std::string shortened(const std::string& token) {
  constexpr std::size_t kMaxLength = 40;
  return token.size() <= kMaxLength ? token : token.substr(0, kMaxLength - 3) + "...";
}

// Builds the document from nlohmann's SAX events (the DOM it would build
// itself, plus the checks). SAX rather than a parser callback, because only
// SAX's parse_error gives the position of a number that overflows a double.
class DocumentBuilder {
 public:
  DocumentBuilder(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  bool null() { return add(nullptr); }
  bool boolean(bool value) { return add(value); }
  bool number_integer(json::number_integer_t value) { return add(value); }
  bool number_unsigned(json::number_unsigned_t value) { return add(value); }
  bool number_float(json::number_float_t value, const json::string_t&) { return add(value); }
  bool string(json::string_t& value) { return add(std::move(value)); }
  bool binary(json::binary_t& value) { return add(json::binary(std::move(value))); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& key) {
    Frame& object = open_.back();
    if (object.value->contains(key)) {
      // nlohmann would keep the last silently; in a project file a repeated
      // key is almost always an editing mistake.
      failure_ = source_ + ": " + pointerTo(key) + ": duplicate key \"" + key +
                 "\": got it twice in one object, expected each key once";
      return false;
    }
    object.key = std::move(key);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const json::exception& error) {
    if (error.id == 406) {  // out_of_range: "number overflow"; `position` is just after the number
      const std::size_t start = position >= last_token.size() ? position - last_token.size() : 0;
      failure_ = at(start) + ": number out of range: got " + shortened(last_token) +
                 ", expected a number within the range of a double (magnitude below 1.8e308)";
    } else {
      // `position` counts the characters read, so the offending one is at position - 1.
      failure_ = at(position == 0 ? 0 : position - 1) + ": JSON syntax error: " + parseErrorDetail(error.what());
    }
    return false;
  }

  json take() {
    if (!failure_.empty()) throw InputError(failure_);
    return std::move(root_);
  }

 private:
  struct Frame {
    json* value;
    std::string key;  // objects: the key of the member being read
  };

  std::string at(std::size_t offset) const {
    const auto [line, column] = lineAndColumn(text_, offset);
    return source_ + ":" + std::to_string(line) + ":" + std::to_string(column);
  }

  // The JSON pointer of member `key` of the innermost open object.
  std::string pointerTo(const std::string& key) const {
    json::json_pointer pointer;
    for (std::size_t i = 0; i + 1 < open_.size(); ++i) {
      const json& container = *open_[i].value;
      if (container.is_array())
        pointer /= container.size() - 1;  // the open child is the last element
      else
        pointer /= open_[i].key;
    }
    pointer /= key;
    return pointer.to_string();
  }

  // Stores a value where the parser is: the root, the next array element or the current member.
  json* place(json&& value) {
    if (open_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Frame& parent = open_.back();
    if (parent.value->is_array()) {
      parent.value->push_back(std::move(value));
      return &parent.value->back();
    }
    return &((*parent.value)[parent.key] = std::move(value));
  }

  bool add(json&& value) {
    place(std::move(value));
    return true;
  }

  bool open(json&& container) {
    if (open_.size() >= static_cast<std::size_t>(kMaxJsonNesting)) {
      const std::size_t offset = offsetBeyondNesting(text_, kMaxJsonNesting).value_or(0);
      failure_ = at(offset) + ": JSON nested too deeply: got more than " + std::to_string(kMaxJsonNesting) +
                 " levels of arrays and objects, expected at most " + std::to_string(kMaxJsonNesting);
      return false;
    }
    open_.push_back({place(std::move(container)), {}});
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  std::string_view text_;
  const std::string& source_;
  json root_;
  std::vector<Frame> open_;  // the open arrays and objects, outermost first
  std::string failure_;
};

}  // namespace

std::pair<std::size_t, std::size_t> lineAndColumn(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::string_view before = text.substr(0, offset);
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  const std::size_t line_start = before.rfind('\n');
  const std::size_t column = line_start == std::string_view::npos ? offset + 1 : offset - line_start;
  return {line, column};
}

std::optional<std::size_t> offsetBeyondNesting(std::string_view text, int max_depth) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::nullopt;
}

json parseJsonDocument(std::string_view text, const std::string& source) {
  DocumentBuilder builder(text, source);
  try {
    json::sax_parse(text.begin(), text.end(), &builder, json::input_format_t::json, /*strict=*/true,
                    /*ignore_comments=*/false);
  } catch (const std::bad_alloc&) {
    throw InputError(source + ": out of memory parsing JSON of " + std::to_string(text.size()) + " bytes");
  } catch (const json::exception& e) {
    throw InputError(source + ": cannot parse JSON: " + parseErrorDetail(e.what()));
  }
  return builder.take();
}

}  // namespace stewart
