// Every example packet of docs/arcos.md (§1.2, §2.1, §3, §4.1, §4.3), as the bytes on the wire.
#pragma once

#include <string_view>

namespace wmaze::protocol::test {

struct GoldenVector {
  std::string_view name;  // what docs/arcos.md calls it
  std::string_view hex;
};

inline constexpr GoldenVector kGoldenVectors[] = {
    {"SYNC0", "FA FB 03 00 00 00"},
    {"SYNC1", "FA FB 03 01 00 01"},
    {"SYNC2", "FA FB 03 02 00 02"},
    {"ENABLE 1", "FA FB 06 04 3B 01 00 05 3B"},
    {"OPEN int 1", "FA FB 06 01 3B 01 00 02 3B"},
    {"VEL -100", "FA FB 06 0B 1B 64 00 6F 1B"},
    {"RVEL -10", "FA FB 06 15 1B 0A 00 1F 1B"},
    {"SYNC2 reply emu", "FA FB 17 02 65 6D 75 00 50 69 6F 6E 65 65 72 00 70 33 64 78 2D 73 68 00 CC D9"},
    {"SIP worked example",
     "FA FB 25 32 E8 03 0C 7E 00 04 64 00 78 00 82 00 00 00 00 1F 00 00 01 03 DC 05 00 00 00 FF 00 82 00 00 20 00 00 "
     "00 62 4F"},
    {"ENCODER", "FA FB 0B 90 40 E2 01 00 D6 FF FF FF 73 E9"},
    {"SERAUX", "FA FB 06 B0 4F 4B 0D FB 5C"},
    {"VEL2 ARIA", "FA FB 06 20 1B F6 04 16 1F"},
    {"VEL2 Player", "FA FB 06 20 3B 0A FB 2B 36"},
};

}  // namespace wmaze::protocol::test
