#include "seanav/logs/rtklib_tag.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "seanav/core/csv.h"

namespace seanav::logs {

namespace {

constexpr std::size_t kHeaderBytes = 60;
constexpr std::size_t kStartBytes = 16;  // tick_f, time, fraction
constexpr std::size_t kBlockBytes = 8;

std::uint32_t U32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

double F64(const unsigned char* p) {
  std::uint64_t u = 0;
  for (int i = 7; i >= 0; --i) u = u << 8 | p[i];
  double d = 0.0;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

// Unwraps a uint32 counter that may pass 2^32 (a ms tick does after 49.7 days).
std::uint64_t Unwrap(std::uint32_t raw, std::uint64_t previous) {
  std::uint64_t x = (previous & ~0xffffffffULL) | raw;
  if (x < previous && previous - x > 0x80000000ULL) x += 0x100000000ULL;
  return x;
}

}  // namespace

GpstNs TimeTagFile::GpstAtOffset(std::uint64_t offset) const {
  const auto it = std::lower_bound(tags.begin(), tags.end(), offset,
                                   [](const TimeTag& t, std::uint64_t o) { return t.offset < o; });
  if (it == tags.end())
    throw std::out_of_range("byte offset " + std::to_string(offset) +
                            " is beyond the last time tag's (" +
                            std::to_string(tags.empty() ? 0 : tags.back().offset) + ")");
  return it->gpst;
}

TimeTagFile ReadRtklibTag(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open the RTKLIB time-tag file");
  const std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
  auto fail = [&](std::size_t at, const std::string& msg) {
    throw DataError(path + ": byte " + std::to_string(at) + ": " + msg);
  };
  if (b.size() < kHeaderBytes + kStartBytes)
    fail(b.size(),
         "the file ends inside its 76-byte header (60 bytes of text, tick, time, "
         "fraction)");
  TimeTagFile f;
  f.header.assign(reinterpret_cast<const char*>(b.data()), kHeaderBytes);
  f.header.erase(std::find(f.header.begin(), f.header.end(), '\0'), f.header.end());
  if (f.header.rfind("TIMETAG", 0) != 0)
    fail(0, "expected the header 'TIMETAG RTKLIB ...', got '" + f.header.substr(0, 20) + "'");
  f.tick_f = U32(&b[kHeaderBytes]);
  const std::uint32_t time = U32(&b[kHeaderBytes + 4]);
  const double fraction = F64(&b[kHeaderBytes + 8]);
  if (!(fraction >= 0.0 && fraction < 1.0))
    fail(kHeaderBytes + 8, "the start's fraction of a second must be in [0, 1)");
  // Seconds since 1970-01-01 on the GPST scale; 1980-01-06 is 3657 days later.
  const std::int64_t since_gps_epoch = static_cast<std::int64_t>(time) - 3657LL * 86400;
  if (since_gps_epoch < 0) fail(kHeaderBytes + 4, "a start before the GPS epoch (1980-01-06)");
  f.start = since_gps_epoch * kNsPerSecond + SecondsToNs(fraction);
  const std::size_t body = b.size() - kHeaderBytes - kStartBytes;
  if (body % kBlockBytes != 0)
    fail(b.size() - body % kBlockBytes,
         std::to_string(body % kBlockBytes) + " trailing bytes: a partial 8-byte block");
  std::uint64_t tick = 0, offset = 0;
  for (std::size_t at = kHeaderBytes + kStartBytes; at < b.size(); at += kBlockBytes) {
    const std::uint64_t t = Unwrap(U32(&b[at]), tick), o = Unwrap(U32(&b[at + 4]), offset);
    if (!f.tags.empty() && (t < tick || o < offset))
      fail(at, "the tick or the byte offset goes back (tick " + std::to_string(t) + " after " +
                   std::to_string(tick) + ", offset " + std::to_string(o) + " after " +
                   std::to_string(offset) + ")");
    tick = t;
    offset = o;
    f.tags.push_back({t, o, f.start + static_cast<GpstNs>(t) * 1'000'000});
  }
  return f;
}

}  // namespace seanav::logs
