// SHA-256, for kine batch's record of a job's inputs: a finished job keeps the hash of what it
// was run from (its manifest entry, the kine version, the bytes of its files), and a rerun
// skips it only while that hash still matches. FIPS 180-4; checked against its test vectors.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace kine::cli {

class Sha256 {
 public:
  Sha256();
  Sha256& add(std::string_view bytes);
  std::array<std::uint8_t, 32> digest();  // ends the hash: add() must not follow
  std::string hex();                      // digest() as 64 lowercase hex digits

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes added
};

std::string sha256Hex(std::string_view bytes);

}  // namespace kine::cli
