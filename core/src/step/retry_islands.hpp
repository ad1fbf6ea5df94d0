// Which fliers a tick's retry and the contacts' extra rounds are for (step.cpp): the islands
// of the fliers that left a line stretched. Contacts are the only coupling between fliers within
// a tick (the wind is one-way), so what one island does cannot change another.
#pragma once

#include <cstdint>
#include <vector>

#include "contact/contact_stats.hpp"

namespace kenka::detail {

// Each flier's island, named by its lowest member: fliers whose objects were broad-phase
// candidates of each other in some substep of the try (`tried.near`), or hooked in `hooked`,
// and so on.
std::vector<int> islands(const ContactStats& tried, const ContactState& hooked, std::size_t fliers);

// Marks every member of island `which` active.
void activate_island(const std::vector<int>& island, int which, std::vector<std::uint8_t>& active);

// A retry's fliers must not have come near the others: their swept boxes over the retry's
// substeps against the others' over the first try's (whose substeps stand). Those they met
// join the retry, with their islands. Returns whether any did.
bool grow_retry(const ContactStats& retry, const ContactStats& first, const std::vector<int>& island,
                std::vector<std::uint8_t>& active);

// The hooks for a retry: the active fliers' as they were at the tick's start, the others' as
// the first try left them; in the contacts' order.
void restore_hooks(ContactState& now, const ContactState& at_start, const std::vector<std::uint8_t>& active);

// What the tick's contacts found: the retry's for the active fliers, the first try's for the
// others (their events and wear first).
ContactStats merge(ContactStats first, ContactStats retry, const std::vector<std::uint8_t>& active);

}  // namespace kenka::detail
