// The comparing gallery's area matching (issue 15, item 9): a run's areas take the colour slots of the reference
// areas they overlap most, whatever ids the run gave them; a split keeps one piece in the reference's slot.
#include "ag/report/compare.hpp"

#include <gtest/gtest.h>
#include <set>
#include <vector>

namespace {

using ag::report::matchToReference;

// A 6 x 2 strip of labels, row-major.
const std::vector<uint16_t> kRef = {1, 1, 2, 2, 3, 3, //
                                    1, 1, 2, 2, 3, 3};

TEST(CompareMatch, TheReferenceMatchesItselfOneToOne) {
    EXPECT_EQ(matchToReference(kRef, kRef), (std::vector<int>{-1, 1, 2, 3}));
}

TEST(CompareMatch, RenumberedAreasKeepTheReferenceSlots) {
    // The same three areas, numbered 3, 1, 2 by the run: each gets the slot of the reference area it covers.
    const std::vector<uint16_t> run = {3, 3, 1, 1, 2, 2, //
                                       3, 3, 1, 1, 2, 2};
    EXPECT_EQ(matchToReference(kRef, run), (std::vector<int>{-1, 2, 3, 1}));
}

TEST(CompareMatch, ASplitKeepsTheLargerPieceInTheSlotAndTheOtherGetsAFreshOne) {
    // Reference area 3 (4 cells) split into run areas 3 (2 of its cells) and 4 (1); area 2 took the fourth cell.
    const std::vector<uint16_t> run = {1, 1, 2, 2, 2, 3, //
                                       1, 1, 2, 2, 3, 4};
    const std::vector<int> slots = matchToReference(kRef, run);
    ASSERT_EQ(slots.size(), 5u);
    EXPECT_EQ(slots[1], 1);
    EXPECT_EQ(slots[2], 2);
    EXPECT_EQ(slots[3], 3);
    EXPECT_EQ(slots[4], 4); // fresh: above the reference's largest label
    // Merged areas: one run area over reference 2 and 3 takes the slot it overlaps most (ties: the lower).
    const std::vector<uint16_t> merged = {1, 1, 2, 2, 2, 2, //
                                          1, 1, 2, 2, 2, 2};
    EXPECT_EQ(matchToReference(kRef, merged), (std::vector<int>{-1, 1, 2}));
}

TEST(CompareMatch, AnAreaWithNoOverlapGetsAFreshSlotAndSlotsHaveDistinctColours) {
    const std::vector<uint16_t> ref = {1, 1, 0, 0, 0, 0};
    const std::vector<uint16_t> run = {0, 0, 1, 1, 2, 2};
    EXPECT_EQ(matchToReference(ref, run), (std::vector<int>{-1, 2, 3}));
    std::set<std::array<uint8_t, 3>> colours;
    for (int s = 0; s < 16; ++s) {
        colours.insert(ag::report::slotColour(s));
    }
    EXPECT_EQ(colours.size(), 16u);
    EXPECT_EQ(ag::report::slotColour(3), ag::report::slotColour(3 + 16));
}

} // namespace
