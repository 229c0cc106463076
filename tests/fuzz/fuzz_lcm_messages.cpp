// fuzz_lcm_messages.cpp — the LCM decoders the programs run on bytes from the bus, besides the
// sensor frame's (fuzz_lcm_sensor_frame): explore.motion_cmd_t in C (explore-link's replay of a
// recorded log, link_replay.c) and in C++ (hostsim's command inbox, run.cpp), and
// explore.explorer_status_t in C++ (hostsim's status inbox) and in C (the bindings the tests and
// the tools' types are checked against).
//
// Input: one byte choosing the decoder (modulo 4), then the packet after its 8-byte
// fingerprint, which the target puts in front, so the mutations land in the fields. Checked:
// a decoder never reads beyond the bytes it is given (ASan: the packet is copied into a buffer
// of exactly its size); what decodes encodes again to the same bytes, as long as the size the
// type reports; motion_cmd_t decodes to the same fields in C and in C++.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "explore/explorer_status_t.hpp"
#include "explore/motion_cmd_t.hpp"
#include "explore_explorer_status_t.h"
#include "explore_motion_cmd_t.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

namespace {

constexpr size_t kFingerprintBytes = 8;

std::vector<uint8_t> with_fingerprint(int64_t hash, const uint8_t *body, size_t n)
{
    std::vector<uint8_t> p(kFingerprintBytes + n);
    const auto h = static_cast<uint64_t>(hash);
    for (size_t i = 0; i < kFingerprintBytes; ++i) {
        p[i] = static_cast<uint8_t>(h >> (56 - 8 * i));
    }
    if (n > 0) {
        std::memcpy(p.data() + kFingerprintBytes, body, n);
    }
    return p;
}

// The encoding of a decoded message is the input's first `len` bytes.
void check_prefix(const std::vector<uint8_t> &packet, const std::vector<uint8_t> &again, int len)
{
    FUZZ_CHECK(len > 0 && static_cast<size_t>(len) <= packet.size());
    FUZZ_CHECK(again.size() >= static_cast<size_t>(len));
    FUZZ_CHECK(std::memcmp(packet.data(), again.data(), static_cast<size_t>(len)) == 0);
}

void motion_cmd_c(const std::vector<uint8_t> &p)
{
    explore_motion_cmd_t m;
    const int n = explore_motion_cmd_t_decode(p.data(), 0, static_cast<int>(p.size()), &m);
    if (n < 0) {
        return;
    }
    FUZZ_CHECK(n == explore_motion_cmd_t_encoded_size(&m));
    std::vector<uint8_t> again(static_cast<size_t>(n));
    FUZZ_CHECK(explore_motion_cmd_t_encode(again.data(), 0, n, &m) == n);
    check_prefix(p, again, n);

    explore::motion_cmd_t cpp;
    FUZZ_CHECK(cpp.decode(p.data(), 0, static_cast<int>(p.size())) == n);
    FUZZ_CHECK(cpp.seq == m.seq && cpp.utime == m.utime && cpp.state == m.state &&
               cpp.frame_status == m.frame_status && cpp.reject_reason == m.reject_reason &&
               cpp.packets_rejected == m.packets_rejected);
    FUZZ_CHECK(std::memcmp(&cpp.v_m_s, &m.v_m_s, sizeof m.v_m_s) == 0);
    FUZZ_CHECK(std::memcmp(&cpp.omega_rad_s, &m.omega_rad_s, sizeof m.omega_rad_s) == 0);
    explore_motion_cmd_t_decode_cleanup(&m);
}

template <class T>
void cpp_round_trip(const std::vector<uint8_t> &p)
{
    T m;
    const int n = m.decode(p.data(), 0, static_cast<int>(p.size()));
    if (n < 0) {
        return;
    }
    FUZZ_CHECK(n == m.getEncodedSize());
    std::vector<uint8_t> again(static_cast<size_t>(n));
    FUZZ_CHECK(m.encode(again.data(), 0, n) == n);
    check_prefix(p, again, n);
}

void status_c(const std::vector<uint8_t> &p)
{
    explore_explorer_status_t m;
    const int n = explore_explorer_status_t_decode(p.data(), 0, static_cast<int>(p.size()), &m);
    if (n < 0) {
        return;
    }
    FUZZ_CHECK(n == explore_explorer_status_t_encoded_size(&m));
    std::vector<uint8_t> again(static_cast<size_t>(n));
    FUZZ_CHECK(explore_explorer_status_t_encode(again.data(), 0, n, &m) == n);
    check_prefix(p, again, n);
    explore_explorer_status_t_decode_cleanup(&m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1 || size > 1u << 16) {
        return -1;
    }
    const uint8_t which = data[0] % 4u;
    const uint8_t *body = data + 1;
    const size_t n = size - 1;
    switch (which) {
    case 0: motion_cmd_c(with_fingerprint(__explore_motion_cmd_t_get_hash(), body, n)); break;
    case 1: cpp_round_trip<explore::motion_cmd_t>(with_fingerprint(explore::motion_cmd_t::getHash(), body, n)); break;
    case 2: cpp_round_trip<explore::explorer_status_t>(with_fingerprint(explore::explorer_status_t::getHash(), body, n)); break;
    default: status_c(with_fingerprint(__explore_explorer_status_t_get_hash(), body, n)); break;
    }
    // and as it is, fingerprint included: a wrong one must be refused, never read past
    const std::vector<uint8_t> raw(data + 1, data + size);
    explore::motion_cmd_t m;
    (void)m.decode(raw.data(), 0, static_cast<int>(raw.size()));
    explore::explorer_status_t s;
    (void)s.decode(raw.data(), 0, static_cast<int>(raw.size()));
    return 0;
}
