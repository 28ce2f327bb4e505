// SHA-256 of a file through OpenSSL's EVP interface: run.json records it for every
// frame so that --resume can tell an intact frame from a truncated or corrupt one.
#include <openssl/evp.h>

#include <array>
#include <cerrno>
#include <fstream>
#include <memory>
#include <vector>

#include "atomic_file.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/frame_io.hpp"

namespace gcm::io {

std::string file_checksum(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw IoError(detail::system_error_text(file, "cannot open for checksum", errno));
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context(EVP_MD_CTX_new(),
                                                                        EVP_MD_CTX_free);
  if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1) {
    throw IoError(file.string() + ": OpenSSL cannot start a SHA-256 digest");
  }
  constexpr std::size_t kBlock = std::size_t{1} << 20;
  std::vector<char> block(kBlock);
  while (stream) {
    stream.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(stream.gcount());
    if (got > 0 && EVP_DigestUpdate(context.get(), block.data(), got) != 1) {
      throw IoError(file.string() + ": OpenSSL SHA-256 update failed");
    }
  }
  if (stream.bad()) throw IoError(detail::system_error_text(file, "cannot read", errno));
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  if (EVP_DigestFinal_ex(context.get(), digest.data(), &length) != 1) {
    throw IoError(file.string() + ": OpenSSL SHA-256 final failed");
  }
  constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int k = 0; k < length; ++k) {
    hex += kHex[digest[k] >> 4];
    hex += kHex[digest[k] & 0xf];
  }
  return hex;
}

}  // namespace gcm::io
