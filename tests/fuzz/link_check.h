/*
 * link_check.h — one link payload through its decoder, with what docs/LINK.md promises of it
 * checked; shared by fuzz_link_rx (the payloads of the packets the receiver delivers) and
 * fuzz_link_payload (payloads straight from the fuzzer).
 */
#ifndef EXPLORE_FUZZ_LINK_CHECK_H
#define EXPLORE_FUZZ_LINK_CHECK_H

#include <stddef.h>
#include <stdint.h>

#include "explore/explorer.h"

/// Decode `n` bytes as the payload of a packet of `type` (link_type_t; TEXT and unknown types
/// have no decoder: nothing happens). A payload that decodes must encode again to the same
/// bytes and hold only values its type allows; one that does not must be refused with
/// LINK_ERR_PAYLOAD and leave the output all zero. With `core` given (else NULL), a CONFIG that
/// decodes goes to explorer_init on it (and, accepted, one frame to explorer_step), a FRAME to
/// explorer_step on an explorer of the default definition.
void link_check_payload(uint8_t type, const uint8_t *payload, size_t n, explorer_t *core);

#endif /* EXPLORE_FUZZ_LINK_CHECK_H */
