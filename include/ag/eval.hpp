#pragma once
/// @file eval.hpp
/// Scoring a segmentation against a ground truth (Bormann et al. benchmark, see README): recall and precision
/// per room and pixel-weighted, room F1 from a one-to-one matching, the recall cap of a furnished map, and a
/// score of the room/corridor kinds.
#include "ag/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ag {

struct SegmentationScore {
    double recallPerRoom = 0.0;    ///< mean over GT rooms ("micro" in the benchmark code)
    double precisionPerRoom = 0.0; ///< mean over segments
    double recallPixel = 0.0;      ///< pixel-weighted ("macro")
    double precisionPixel = 0.0;
    int gtRooms = 0;
    int segments = 0;
    /// 2 · matchedRooms / (gtRooms + segments), 0 when both are 0.
    double roomF1 = 0.0;
    /// GT rooms matched one to one with a segment: IoU (overlap / union of their pixels) above 0.5.
    int matchedRooms = 0;
};

/// Ground-truth rooms as an image of room ids: 0 = no room space, 1 .. count-1 = one room each.
struct GroundTruthRooms {
    int width = 0;
    int height = 0;
    int count = 1;               ///< number of ids including 0
    std::vector<int32_t> roomOf; ///< row-major, width * height
};

/// Bormann format: grey thresholded at 250 (white = room space), every 8-connected white region one room.
/// @throws InputError if gt.size() != width * height.
GroundTruthRooms groundTruthFromGrey(const std::vector<uint8_t> &gt, int width, int height);

/// Colour format: `rgb` holds 0xRRGGBB per pixel; every 8-connected region of one colour that is neither
/// white nor black is one room. @throws InputError if rgb.size() != width * height.
GroundTruthRooms groundTruthFromColour(const std::vector<uint32_t> &rgb, int width, int height);

/// Reads an image (PNG or anything OpenCV decodes; grey, grey+alpha, RGB or RGBA, 8 or 16 bit) as 0xRRGGBB per
/// pixel; fully transparent pixels become black. @throws InputError "eval: PATH: ...".
std::vector<uint32_t> loadColourImage(const std::string &path, int &width, int &height);

/// How each GT room (by id) was matched: used by the kind score.
struct RoomMatch {
    long pixels = 0;      ///< size of the GT room
    bool kept = false;    ///< more than minPixels pixels
    uint16_t best = 0;    ///< kept segment overlapping it most (lowest id on ties), 0 = none
    uint16_t matched = 0; ///< segment matched one to one (IoU > 0.5), 0 = none
};

struct SegmentationDetail {
    SegmentationScore score;
    std::vector<RoomMatch> rooms; ///< indexed by GT room id (entry 0 unused)
};

/// Scores `labels` (0 = none, else segment id) against GT rooms. Rooms and segments of <= minPixels pixels are
/// dropped; a segment's size counts all its labelled pixels, also those in no GT room.
/// @throws InputError if sizes differ.
SegmentationDetail scoreRooms(const GroundTruthRooms &gt, const std::vector<uint16_t> &labels, int minPixels = 100);

/// What is wrong with a labelled pixel (the `errors` figure layer).
enum class SegmentationError : uint8_t {
    kNone = 0,    ///< unlabelled (or in a GT room too small to be scored)
    kMerged = 1,  ///< in a GT room whose best segment is also the best segment of another GT room
    kSplit = 2,   ///< in a GT room spread over several segments, and not in its merged segment
    kOutside = 3, ///< labelled, but in no GT room
    kCorrect = 4, ///< labelled, in a GT room that is neither merged nor split
};

/// One kept GT room of the per-room error table.
struct RoomErrorRow {
    int room = 0;                    ///< GT room id (1 ..)
    long pixels = 0;                 ///< size of the GT room
    uint16_t best = 0;               ///< label of the kept segment overlapping it most (0 = none)
    long bestPixels = 0;             ///< size of that segment (all its labelled pixels)
    double recall = 0.0;             ///< overlap / room pixels
    double precision = 0.0;          ///< overlap / segment pixels
    double iou = 0.0;                ///< overlap / union
    std::vector<int> mergedWith;     ///< other kept GT rooms whose best segment is `best`
    std::vector<uint16_t> splitInto; ///< kept segments holding a share of the room (>= splitShare), if 2 or more
    Point2 labelPoint;               ///< a pixel centre inside the room [px]
};

/// Where a segmentation is wrong, per pixel and per GT room: the data of the `errors` layer and the report's
/// per-room table.
struct SegmentationErrors {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> pixels;     ///< SegmentationError per pixel, row-major; empty = no ground truth
    std::vector<RoomErrorRow> rooms; ///< kept GT rooms, by id
    std::vector<std::vector<Ring>>
        outlines;           ///< per kept GT room (same order as rooms): outer rings along pixel edges [px]
    int mergedRooms = 0;    ///< rooms with a non-empty mergedWith
    int splitRooms = 0;     ///< rooms with a non-empty splitInto
    long outsidePixels = 0; ///< labelled pixels in no GT room
    [[nodiscard]] bool empty() const { return pixels.empty(); }
};

/// Classifies the errors of `labels` against GT rooms, with the same dropping of rooms and segments of
/// <= minPixels pixels as scoreRooms (the same best segments). A room is split when two or more kept segments
/// each hold more than `splitShare` of it. @throws InputError if sizes differ.
SegmentationErrors classifyErrors(const GroundTruthRooms &gt, const std::vector<uint16_t> &labels, int minPixels = 100,
                                  double splitShare = 0.1);

/// gt: grey image (thresholded at 250, white = room space); labels: 0 = none, else segment id.
/// Rooms/segments of <= minPixels pixels are dropped. @throws InputError if sizes differ.
SegmentationScore scoreSegmentation(const std::vector<uint8_t> &gt, const std::vector<uint16_t> &labels, int width,
                                    int height, int minPixels = 100);

/// The best any labelling of the free cells can reach: the GT restricted to `freeMask` (non-zero = free),
/// each room labelled by its own id, scored against the GT. Its recall fields are the recall cap.
/// @throws InputError if sizes differ or there are more rooms than a 16-bit label holds.
SegmentationScore recallCap(const GroundTruthRooms &gt, const std::vector<uint8_t> &freeMask, int minPixels = 100);

/// One room of a generator's ground-truth file (areagraph-floorgen format).
struct GtKindRoom {
    int id = 0;
    bool corridor = false;
    int x = 0; ///< point_px: a pixel inside the room's GT region
    int y = 0;
};

/// Reads the rooms of a ground-truth JSON file {"format":"areagraph-floorgen", "version":1, ...,
/// "rooms":[{"id", "kind":"room"|"corridor", "point_px":[x,y], ...}]}. @throws InputError "eval: PATH: ...".
std::vector<GtKindRoom> loadGtKinds(const std::string &path);

/// Reads the area kinds of an areagraph.json: entry `label` (= area id + 1) is 1 for a corridor, 0 for any other
/// kind, -1 for no such area; size 65536. @throws InputError "eval: PATH: ...".
std::vector<int8_t> loadAreaKinds(const std::string &path);

struct KindScore {
    int gtCorridors = 0;     ///< GT corridors that were scored (their room is kept)
    int corridorsRight = 0;  ///< ... whose best segment is a corridor
    int gtKindRooms = 0;     ///< GT rooms of kind "room" that were scored
    int roomsAsCorridor = 0; ///< ... whose one-to-one matched segment is a corridor
    /// corridorsRight / gtCorridors; NaN when there are no GT corridors.
    double corridorAccuracy = 0.0;
};

/// For every GT corridor: its best segment is the one matched one to one, else the one overlapping it most; it
/// is right when that segment is a corridor. GT rooms of <= minPixels pixels (dropped by the scoring) are left
/// out. `gtName` / `areasName` name the files in messages.
/// @throws InputError if a point lies outside the image or in no GT room, or a segment has no area kind.
KindScore scoreKinds(const GroundTruthRooms &gt, const SegmentationDetail &detail, const std::vector<GtKindRoom> &rooms,
                     const std::vector<int8_t> &segmentIsCorridor, const std::string &gtName,
                     const std::string &areasName);

} // namespace ag
