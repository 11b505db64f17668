#pragma once
/// The value of an operation that can fail, or the reason why it failed.
///
/// C++20 has no std::expected, and the bus layer returns status codes rather than throwing
/// (the loop contract of ros2_control). Result<T, E> is the small subset of std::expected we
/// need: it holds either a T or an E, in place (no heap of its own), and says which.
#include <cstdlib>
#include <type_traits>
#include <utility>
#include <variant>

namespace hal::can {

/// Marks an error value, so that Result<T, E> can be built from it even when T and E are the
/// same type: `return Failure{reason};`.
template <typename E>
struct Failure {
  E error;
};
template <typename E>
Failure(E) -> Failure<E>;

/// Either a value of type T or an error of type E. Accessing the side that is not held is a
/// programming error and aborts (the bus layer is built without exceptions in mind).
template <typename T, typename E>
class [[nodiscard]] Result {
 public:
  Result(T value) : storage_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit on purpose
  template <typename F>
  requires std::is_constructible_v<E, F&&> Result(Failure<F> failure)  // NOLINT: implicit on purpose
      : storage_(std::in_place_index<1>, std::move(failure.error)) {}

  [[nodiscard]] bool has_value() const noexcept { return storage_.index() == 0; }
  explicit operator bool() const noexcept { return has_value(); }

  [[nodiscard]] T& value() & { return *checked_value(); }
  [[nodiscard]] const T& value() const& { return *checked_value(); }
  [[nodiscard]] T&& value() && { return std::move(*checked_value()); }
  [[nodiscard]] const E& error() const& { return *checked_error(); }
  [[nodiscard]] E&& error() && { return std::move(*checked_error()); }

  T* operator->() { return checked_value(); }
  const T* operator->() const { return checked_value(); }
  T& operator*() & { return *checked_value(); }
  const T& operator*() const& { return *checked_value(); }

 private:
  // get_if rather than get: no bad_variant_access path, a wrong access is an abort.
  template <typename P>
  static P checked(P pointer) {
    if (pointer == nullptr) std::abort();
    return pointer;
  }
  T* checked_value() { return checked(std::get_if<0>(&storage_)); }
  const T* checked_value() const { return checked(std::get_if<0>(&storage_)); }
  E* checked_error() { return checked(std::get_if<1>(&storage_)); }
  const E* checked_error() const { return checked(std::get_if<1>(&storage_)); }

  std::variant<T, E> storage_;
};

}  // namespace hal::can
