// The byte messages a sandboxed reader sends back over its pipe: values and arrays appended to a
// string, and read back with every length checked against what is left (a child that died
// mid-message, or a reader that returned garbage, must give an error, never a wild read).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace reuleaux::io::bytes {

struct Out {
  std::string data;
  template <class T>
  void value(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    data.append(reinterpret_cast<const char*>(&x), sizeof x);
  }
  void text(const std::string& s) { value(std::uint64_t(s.size())), data.append(s); }
  template <class Derived>
  void matrix(const Eigen::PlainObjectBase<Derived>& m) {
    value(std::uint64_t(m.rows())), value(std::uint64_t(m.cols()));
    data.append(reinterpret_cast<const char*>(m.data()), sizeof(typename Derived::Scalar) * std::size_t(m.size()));
  }
  void ints(const std::vector<int>& v) {
    value(std::uint64_t(v.size()));
    data.append(reinterpret_cast<const char*>(v.data()), sizeof(int) * v.size());
  }
};

/// Thrown on a message shorter than it says, or an array over `max_elements`.
struct Malformed : std::runtime_error {
  Malformed() : std::runtime_error("malformed message") {}
};

struct In {
  const std::string& data;
  std::uint64_t max_elements;
  std::size_t at = 0;
  const char* take(std::size_t n) {
    if (data.size() - at < n) throw Malformed();
    const char* p = data.data() + at;
    at += n;
    return p;
  }
  template <class T>
  T value() {
    T x;
    std::memcpy(&x, take(sizeof x), sizeof x);
    return x;
  }
  std::string text() {
    const auto n = value<std::uint64_t>();
    if (n > data.size()) throw Malformed();
    return std::string(take(std::size_t(n)), std::size_t(n));
  }
  template <class M>
  M matrix() {
    const auto r = value<std::uint64_t>(), c = value<std::uint64_t>();
    if ((M::RowsAtCompileTime != Eigen::Dynamic && r != std::uint64_t(M::RowsAtCompileTime)) ||
        (M::ColsAtCompileTime != Eigen::Dynamic && c != std::uint64_t(M::ColsAtCompileTime)) || r > max_elements || c > max_elements ||
        (r > 0 && c > max_elements / r))
      throw Malformed();
    M m;
    m.resize(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
    const std::size_t n = sizeof(typename M::Scalar) * std::size_t(r * c);
    const char* q = take(n);
    if (n > 0) std::memcpy(m.data(), q, n);
    return m;
  }
  std::vector<int> ints() {
    const auto n = value<std::uint64_t>();
    if (n > max_elements) throw Malformed();
    std::vector<int> v(static_cast<std::size_t>(n));
    const char* q = take(4 * std::size_t(n));
    if (n > 0) std::memcpy(v.data(), q, 4 * std::size_t(n));
    return v;
  }
  bool done() const { return at == data.size(); }
};

}  // namespace reuleaux::io::bytes
