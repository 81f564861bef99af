#include "algorithms/core/sha256.hpp"

#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

namespace pickline {
namespace {

std::string hexOf(std::string_view text) {
    Sha256 h;
    h.update(text);
    return Sha256::toHex(h.finish()).data();
}

// FIPS 180-4's examples (NIST's SHA256.pdf and SHA2_Additional.pdf).
TEST(Sha256, KnownVectors) {
    EXPECT_EQ(hexOf(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(hexOf("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(hexOf("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(hexOf("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopq"
                    "rsmnopqrstnopqrstu"),
              "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
}

TEST(Sha256, MillionAsInOddPiecesMatchesOneCall) {
    const std::string a(1000000, 'a');
    const char* expect = "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0";
    EXPECT_EQ(hexOf(a), expect);
    Sha256 h;
    std::size_t at = 0;
    for (std::size_t piece = 1; at < a.size(); piece = piece * 7 % 131 + 1) {
        const std::size_t n = piece < a.size() - at ? piece : a.size() - at;
        h.update(std::string_view(a).substr(at, n));
        at += n;
    }
    EXPECT_EQ(std::string(Sha256::toHex(h.finish()).data()), expect);
}

// Messages whose padding falls on either side of the 56- and 64-byte boundaries (digests from
// coreutils' sha256sum).
TEST(Sha256, PaddingEdgesAndResetAfterFinish) {
    EXPECT_EQ(hexOf(std::string(55, 'x')), "d5e285683cd4efc02d021a5c62014694958901005d6f71e89e0989fac77e4072");
    EXPECT_EQ(hexOf(std::string(56, 'x')), "04c26261370ee7541549d16dee320c723e3fd14671e66a099afe0a377c16888e");
    EXPECT_EQ(hexOf(std::string(63, 'x')), "75220b47218278e656f2013bb8f0c455a25eaf01e86c64924e9d48d89776d6f2");
    EXPECT_EQ(hexOf(std::string(64, 'x')), "7ce100971f64e7001e8fe5a51973ecdfe1ced42befe7ee8d5fd6219506b5393c");
    EXPECT_EQ(hexOf(std::string(65, 'x')), "9537c5fdf120482f7d58d25e9ed583f52c02b4e304ea814db1633ad565aed7e9");
    Sha256 h;
    h.update("abc");
    (void)h.finish();
    EXPECT_EQ(std::string(Sha256::toHex(h.finish()).data()),
              "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    const std::vector<std::uint8_t> bytes = {'a', 'b', 'c'};
    EXPECT_EQ(std::string(Sha256::toHex(Sha256::of(bytes)).data()),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace pickline
