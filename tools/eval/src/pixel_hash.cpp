#include <openssl/evp.h>

#include "obscura/image_compare.h"

namespace obscura {

std::string pixelHash(int width, int height, const std::string& format, const void* data, size_t rowBytes,
                      size_t strideBytes) {
    EVP_MD_CTX* ctx = EVP_MD_CTX_new();
    EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
    const std::string header = std::to_string(width) + "x" + std::to_string(height) + " " + format + "\n";
    EVP_DigestUpdate(ctx, header.data(), header.size());
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (int y = 0; y < height; ++y) EVP_DigestUpdate(ctx, bytes + size_t(y) * strideBytes, rowBytes);
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    EVP_DigestFinal_ex(ctx, digest, &len);
    EVP_MD_CTX_free(ctx);
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < len; ++i) {
        out += hex[digest[i] >> 4];
        out += hex[digest[i] & 15];
    }
    return out;
}

}  // namespace obscura
