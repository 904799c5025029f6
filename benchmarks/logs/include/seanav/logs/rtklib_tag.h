// RTKLIB time-tag files (.tag), written beside a logged stream by RTKLIB's str2str/strsvr with
// time tags on (docs/logs.md): they give a raw log, an IMU CSV for instance, its GPST.
//
// Layout (little-endian): a 60-byte header (ASCII "TIMETAG RTKLIB <version>", NUL padded),
// uint32 tick_f (the host's ms tick at the start), uint32 time (GPST of the start, whole
// seconds since 1970-01-01 counted without leap seconds) and float64 fraction (its fraction of
// a second); then 8-byte blocks: uint32 tick (ms since the start), uint32 byte offset (how much
// of the stream file had been written by then). Every error names the file, the byte offset and
// what was expected (DataError, core/csv.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "seanav/logs/rtklib_pos.h"

namespace seanav::logs {

struct TimeTag {
  std::uint64_t tick_ms = 0;  ///< ms since the start (unwrapped past 2^32)
  std::uint64_t offset = 0;   ///< bytes of the stream file written by then (unwrapped)
  GpstNs gpst = 0;            ///< start + tick
};

struct TimeTagFile {
  std::string header;         ///< the header's text, NULs stripped
  std::uint32_t tick_f = 0;   ///< the host's tick at the start (ms)
  GpstNs start = 0;           ///< GPST of the start
  std::vector<TimeTag> tags;  ///< in file order; tick and offset never decrease

  /// The GPST by which the stream file held `offset` bytes: the first tag whose offset reaches
  /// it. Throws std::out_of_range if no tag does (the stream ended before).
  GpstNs GpstAtOffset(std::uint64_t offset) const;
};

/// Reads a .tag file. Throws DataError: a short or foreign header, a partial last block, ticks
/// or offsets that go back.
TimeTagFile ReadRtklibTag(const std::string& path);

}  // namespace seanav::logs
