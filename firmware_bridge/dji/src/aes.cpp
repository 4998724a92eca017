#include "firmware_bridge/dji/aes.hpp"

#include <openssl/evp.h>

#include <stdexcept>

namespace firmware_bridge::dji {

std::optional<AppKey> parse_app_key(std::string_view hex) {
  if (hex.size() != 64) return std::nullopt;
  auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  AppKey key{};
  for (std::size_t i = 0; i < key.size(); ++i) {
    const int hi = nibble(hex[2 * i]);
    const int lo = nibble(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    key[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  return key;
}

struct AesEcb::Contexts {
  EVP_CIPHER_CTX* enc = nullptr;
  EVP_CIPHER_CTX* dec = nullptr;
  ~Contexts() {
    EVP_CIPHER_CTX_free(enc);
    EVP_CIPHER_CTX_free(dec);
  }
};

namespace {

EVP_CIPHER_CTX* make_context(const AppKey& key, int encrypt) {
  EVP_CIPHER_CTX* ctx = EVP_CIPHER_CTX_new();
  if (ctx == nullptr ||
      EVP_CipherInit_ex(ctx, EVP_aes_256_ecb(), nullptr, key.data(), nullptr, encrypt) != 1 ||
      EVP_CIPHER_CTX_set_padding(ctx, 0) != 1) {
    EVP_CIPHER_CTX_free(ctx);
    throw std::runtime_error("dji::AesEcb: OpenSSL could not set up AES-256-ECB");
  }
  return ctx;
}

// ECB has no state between blocks, so one EVP_CipherUpdate over the whole
// (block-aligned) buffer is the same as block-by-block.
bool run(EVP_CIPHER_CTX* ctx, std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
  if (in.size() != out.size() || in.size() % kAesBlock != 0) return false;
  if (in.empty()) return true;
  int written = 0;
  if (EVP_CipherUpdate(ctx, out.data(), &written, in.data(), static_cast<int>(in.size())) != 1) {
    return false;
  }
  return static_cast<std::size_t>(written) == in.size();
}

}  // namespace

AesEcb::AesEcb(const AppKey& key) : ctx_(std::make_unique<Contexts>()) {
  ctx_->enc = make_context(key, 1);
  ctx_->dec = make_context(key, 0);
}
AesEcb::~AesEcb() = default;
AesEcb::AesEcb(AesEcb&&) noexcept = default;
AesEcb& AesEcb::operator=(AesEcb&&) noexcept = default;

bool AesEcb::encrypt(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) const {
  return run(ctx_->enc, in, out);
}
bool AesEcb::decrypt(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) const {
  return run(ctx_->dec, in, out);
}

}  // namespace firmware_bridge::dji
