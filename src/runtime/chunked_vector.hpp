// Append-only storage in fixed-size chunks: push_back never moves or copies what is stored, so a
// real-time thread appending for hours pays one small allocation (~64 KB, uninitialised) per chunk
// instead of a vector's growing reallocation (a copy of everything so far: milliseconds at 100 MB).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

namespace frlio::runtime {

template <typename T>
class ChunkedVector {
 public:
  /// Elements per chunk; the default keeps a chunk near 64 KB (below malloc's mmap threshold).
  explicit ChunkedVector(std::size_t chunk_elements = default_chunk_elements())
      : chunk_elements_(chunk_elements ? chunk_elements : 1) {
    chunks_.reserve(4096);  // the chunk table: reallocated (pointers only) beyond 4096 chunks
  }
  ~ChunkedVector() { clear(); }
  ChunkedVector(const ChunkedVector&) = delete;
  ChunkedVector& operator=(const ChunkedVector&) = delete;

  void push_back(const T& value) {
    if (size_ == chunks_.size() * chunk_elements_)
      chunks_.push_back(allocator_.allocate(chunk_elements_));
    std::construct_at(&chunks_[size_ / chunk_elements_][size_ % chunk_elements_], value);
    ++size_;
  }

  /// Allocates chunks for `n` elements now and touches every page of them (off the real-time
  /// thread): a first touch is a page fault, 14 µs median and 40 µs p99 on this VM, which would
  /// otherwise land on the appending thread. Beyond `n` push_back adds chunks as needed, still
  /// without moving anything (but then faulting).
  void reserve(std::size_t n) {
    while (chunks_.size() * chunk_elements_ < n) {
      T* chunk = allocator_.allocate(chunk_elements_);
      prefault(chunk, chunk_elements_ * sizeof(T));
      chunks_.push_back(chunk);
    }
  }

  void clear() {
    for (std::size_t k = 0; k < size_; ++k) std::destroy_at(&(*this)[k]);
    for (T* chunk : chunks_) allocator_.deallocate(chunk, chunk_elements_);
    chunks_.clear();
    size_ = 0;
  }

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] const T& operator[](std::size_t k) const {
    return chunks_[k / chunk_elements_][k % chunk_elements_];
  }
  [[nodiscard]] T& operator[](std::size_t k) {
    return chunks_[k / chunk_elements_][k % chunk_elements_];
  }

  /// A contiguous copy (for sorting, writing): call it off the real-time thread.
  [[nodiscard]] std::vector<T> to_vector() const {
    std::vector<T> out;
    out.reserve(size_);
    for (std::size_t k = 0; k < size_; ++k) out.push_back((*this)[k]);
    return out;
  }

  static constexpr std::size_t default_chunk_elements() {
    return sizeof(T) >= 65536 ? 1 : 65536 / sizeof(T);
  }

 private:
  static void prefault(void* storage, std::size_t bytes) {
    constexpr std::size_t kPage = 4096;  // smallest page size; larger pages are touched anyway
    auto* p = static_cast<volatile unsigned char*>(storage);
    for (std::size_t off = 0; off < bytes; off += kPage) p[off] = 0;
    if (bytes > 0) p[bytes - 1] = 0;
  }

  std::allocator<T> allocator_;
  std::size_t chunk_elements_;
  std::size_t size_ = 0;
  std::vector<T*> chunks_;
};

}  // namespace frlio::runtime
