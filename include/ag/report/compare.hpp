#pragma once
/// @file compare.hpp
/// The comparing gallery (issue 15, item 9): area colours that stay the same across a sweep. Every job's areas are
/// matched to a reference run of the same map by overlap, and each job gets `cmp.png`, its labels drawn over the
/// map in the colours of the reference areas they match, cropped to the reference's mapped region. All images of a
/// map share one crop and size, so two cells can be shown side by side or as a difference.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ag::report {

/// The colour slot of every area of a run, matched to a reference run of the same map by overlap.
/// Labels are area id + 1 (0 = no area), as in labels.png; both images have the same size.
/// @return slot[k] for label k (slot[0] = -1): the reference label r that area k overlaps most, when k is the
///         area that overlaps r most; every other area (a second piece of a split, or no overlap) gets a fresh slot
///         above the reference's largest label, in label order. Matching the reference to itself is the identity.
std::vector<int> matchToReference(const std::vector<uint16_t> &reference, const std::vector<uint16_t> &run);

/// The RGB colour of a slot (a fixed palette of light, distinct colours; slot < 0: none).
std::array<uint8_t, 3> slotColour(int slot);

/// Writes DIR/<job>/cmp.png for every ok job with a labels.png and records it in `results` (files.cmp and
/// cmp_ref, the reference job's id). The reference of a map is its first ok job (by index) with labels.png.
/// An image made for the same reference before (cmp.ref in the job folder) is kept. Jobs without labels.png
/// (--keep without it) get none; a job whose labels cannot be read keeps its thumbnail only.
/// @return the number of images written now.
int addComparisonImages(nlohmann::json &results, const std::string &dir);

} // namespace ag::report
