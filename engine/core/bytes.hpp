#pragma once
// Bytes in memory, for checkpoints and every Effect's saved state: an append-only writer and a
// bounds-checked reader (a truncated or corrupted buffer is an error, never a read past the
// end). Plain memory, no files (io/binary_io.hpp writes and reads those), so any room may use
// them.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace dem {

class ByteWriter {
 public:
  // A writer that only counts (countOnly): run a serialisation through one first, then
  // reserve() the real writer's buffer, which is then allocated once. A buffer grown by
  // appends holds the old and the new buffer at its last reallocation: a checkpoint of 1e5
  // particles (292 B each) added 700 B per particle to the resident peak that way, 521 now
  // (`dem_bench memory --checkpoint FILE`).
  explicit ByteWriter(bool countOnly = false) : countOnly_(countOnly) {}
  std::size_t size() const { return countOnly_ ? counted_ : bytes.size(); }
  void reserve(std::size_t n) { bytes.reserve(n); }
  template <class T>
  void put(const T& v) {
    append(&v, sizeof(T));
  }
  template <class T>
  void putVector(const std::vector<T>& v) {
    put<uint64_t>(v.size());
    append(v.data(), v.size() * sizeof(T));
  }
  void putString(const std::string& s) {
    put<uint64_t>(s.size());
    append(s.data(), s.size());
  }
  void append(const void* d, std::size_t n) {
    if (countOnly_)
      counted_ += n;
    else
      bytes.append(static_cast<const char*>(d), n);
  }
  std::string bytes;

 private:
  bool countOnly_ = false;
  std::size_t counted_ = 0;
};

class ByteReader {
 public:
  ByteReader(const char* d, std::size_t n) : d_(d), n_(n) {}
  template <class T>
  bool get(T& v) {
    if (n_ - pos_ < sizeof(T)) return false;
    std::memcpy(&v, d_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  template <class T>
  bool getVector(std::vector<T>& v, uint64_t maxCount) {
    uint64_t n;
    if (!get(n) || n > maxCount || (n_ - pos_) / sizeof(T) < n) return false;
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), d_ + pos_, n * sizeof(T));  // data() may be null when empty
    pos_ += n * sizeof(T);
    return true;
  }
  bool getString(std::string& s, uint64_t maxLen) {
    uint64_t n;
    if (!get(n) || n > maxLen || n_ - pos_ < n) return false;
    s.assign(d_ + pos_, n);
    pos_ += n;
    return true;
  }
  std::size_t remaining() const { return n_ - pos_; }

 private:
  const char* d_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

}  // namespace dem
