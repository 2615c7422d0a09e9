// Walks messages with the io codec's field lists (io/codec/message_fields.hpp), so the printed
// names and order are exactly the .msg ones.
#include "dds/echo_format.hpp"
#include "dds/topic_types.hpp"

#include <cstdio>
#include <type_traits>

#include "io/codec/message_fields.hpp"
#include "io/codec/wire_visitors.hpp"

namespace frlio::dds {
namespace {

using io::codec::detail::Fields;
using io::codec::detail::IsStdArray;
using io::codec::detail::IsStdVector;

template <class T>
std::string scalar_text(const T& v) {
  char buf[64];
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_floating_point_v<T>) {
    std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(v));
    std::string s = buf;
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // 1 -> 1.0 like ROS
    return s;
  } else if constexpr (std::is_signed_v<T>) {
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
    return buf;
  } else {
    std::snprintf(buf, sizeof buf, "%llu", static_cast<unsigned long long>(v));
    return buf;
  }
}

template <class T>
constexpr bool kIsLeaf = std::is_arithmetic_v<T> || std::is_same_v<T, std::string>;

class YamlWriter {
 public:
  explicit YamlWriter(std::size_t max_array) : max_array_(max_array) {}

  template <class T>
  void operator()(const char* name, const T& v) {
    field(name, v);
  }

  template <class T>
  void fields_of(const T& v) {
    Fields<T>::apply(*this, v);
  }

  std::string out;

 private:
  void indent() { out.append(static_cast<std::size_t>(depth_) * 2, ' '); }

  template <class T>
  std::string leaf(const T& v) {
    if constexpr (std::is_same_v<T, std::string>) {
      return "'" + v + "'";
    } else {
      return scalar_text(v);
    }
  }

  template <class C>
  void inline_list(const C& c) {
    out += '[';
    std::size_t i = 0;
    for (const auto& e : c) {
      if (i == max_array_) {
        out += ", '...' (" + std::to_string(c.size()) + " elements)";
        break;
      }
      if (i++ > 0) out += ", ";
      out += leaf(e);
    }
    out += "]\n";
  }

  template <class T>
  void field(const char* name, const T& v) {
    indent();
    out += name;
    out += ':';
    if constexpr (kIsLeaf<T>) {
      out += ' ' + leaf(v) + '\n';
    } else if constexpr (IsStdArray<T>::value || IsStdVector<T>::value) {
      using E = typename T::value_type;
      if constexpr (kIsLeaf<E>) {
        out += ' ';
        inline_list(v);
      } else if (v.empty()) {
        out += " []\n";
      } else {
        out += '\n';
        std::size_t i = 0;
        for (const E& e : v) {
          if (i++ == max_array_) {
            indent();
            out += "- '...' (" + std::to_string(v.size()) + " elements)\n";
            break;
          }
          item(e);
        }
      }
    } else {
      out += '\n';
      ++depth_;
      fields_of(v);
      --depth_;
    }
  }

  // A sequence element: "- " then the first field on the same line, the rest aligned under it.
  template <class E>
  void item(const E& e) {
    YamlWriter sub(max_array_);
    sub.fields_of(e);
    std::size_t start = 0;
    bool first = true;
    while (start < sub.out.size()) {
      const std::size_t end = sub.out.find('\n', start);
      indent();
      out += first ? "- " : "  ";
      out.append(sub.out, start, end - start + 1);
      start = end + 1;
      first = false;
    }
  }

  std::size_t max_array_;
  int depth_ = 0;
};

template <class T>
EchoResult decode_to_yaml(std::span<const uint8_t> cdr, std::size_t max_array) {
  T m;
  EchoResult r;
  r.check = decode_and_check(cdr, m);
  if (r.check.ok() || r.check.reject != SampleReject::kDecode) r.text = to_yaml(m, max_array);
  return r;
}

}  // namespace

template <io::codec::CodecMessage T>
std::string to_yaml(const T& m, std::size_t max_array_elements) {
  YamlWriter w(max_array_elements);
  w.fields_of(m);
  return w.out;
}

EchoResult cdr_to_yaml(std::string_view ros_type, std::span<const uint8_t> cdr,
                       std::size_t max_array_elements) {
#define FRLIO_DDS_ECHO(Type)                                       \
  if (ros_type == io::codec::ros2_type_name<io::msg::Type>()) {    \
    return decode_to_yaml<io::msg::Type>(cdr, max_array_elements); \
  }
  FRLIO_DDS_FOR_EACH_TOPIC_TYPE(FRLIO_DDS_ECHO)
#undef FRLIO_DDS_ECHO
  return {{SampleReject::kDecode, "no decoder for type " + std::string(ros_type)}, ""};
}

#define FRLIO_DDS_INSTANTIATE(Type) \
  template std::string to_yaml<io::msg::Type>(const io::msg::Type&, std::size_t);
FRLIO_DDS_FOR_EACH_TOPIC_TYPE(FRLIO_DDS_INSTANTIATE)
#undef FRLIO_DDS_INSTANTIATE

}  // namespace frlio::dds
