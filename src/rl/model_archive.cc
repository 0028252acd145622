#include "rl/model_archive.h"

#include <cstdint>

#include <fmt/format.h>

#include "rl/model_file.h"

namespace wingman::rl {

namespace {

constexpr std::uint32_t kEndOfDirectory = 0x06054b50, kDirectoryEntry = 0x02014b50, kLocalHeader = 0x04034b50;
constexpr std::size_t kEndSize = 22, kEntrySize = 46, kLocalSize = 30;
constexpr std::size_t kMaxRecords = 4096, kMaxNameBytes = 1024;

std::uint32_t U16(std::string_view b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8;
}
std::uint32_t U32(std::string_view b, std::size_t at) { return U16(b, at) | U16(b, at + 2) << 16; }

}  // namespace

void CheckModelArchive(std::string_view b, const std::string& origin) {
  auto fail = [&](const std::string& what) {
    return ModelError(
        fmt::format("{}: not a Wingman model file ({}; expected a .pt file written by wingman train)", origin, what));
  };
  if (b.size() < kEndSize) throw fail("too short for a zip archive");
  // the end-of-directory record: within the last 22 + 65535 (comment) bytes
  std::size_t end = std::string_view::npos;
  const std::size_t lowest = b.size() > kEndSize + 0xffff ? b.size() - kEndSize - 0xffff : 0;
  for (std::size_t at = b.size() - kEndSize + 1; at-- > lowest;) {
    if (U32(b, at) == kEndOfDirectory && at + kEndSize + U16(b, at + 20) == b.size()) {
      end = at;
      break;
    }
  }
  if (end == std::string_view::npos) throw fail("no zip directory at its end");
  const std::size_t records = U16(b, end + 10), dir_size = U32(b, end + 12), dir_offset = U32(b, end + 16);
  if (U16(b, end + 4) != 0 || U16(b, end + 6) != 0 || U16(b, end + 8) != records)
    throw fail("a multi-part zip archive");
  if (records == 0 || records > kMaxRecords) throw fail(fmt::format("{} records", records));
  if (dir_offset > end || dir_size > end - dir_offset) throw fail("the zip directory lies outside the file");
  std::size_t at = dir_offset;
  const std::size_t dir_end = dir_offset + dir_size;
  bool pickle = false;
  std::uintmax_t unpacked = 0;
  for (std::size_t r = 0; r < records; ++r) {
    if (at + kEntrySize > dir_end || U32(b, at) != kDirectoryEntry)
      throw fail(fmt::format("record {} is malformed", r));
    const std::uint32_t method = U16(b, at + 10), packed = U32(b, at + 20), size = U32(b, at + 24);
    const std::size_t name_len = U16(b, at + 28), extra_len = U16(b, at + 30), comment_len = U16(b, at + 32);
    const std::size_t local = U32(b, at + 42);
    if (name_len == 0 || name_len > kMaxNameBytes) throw fail(fmt::format("record {} has a {}-byte name", r, name_len));
    const std::size_t next = at + kEntrySize + name_len + extra_len + comment_len;
    if (next > dir_end) throw fail(fmt::format("record {} runs past the zip directory", r));
    const std::string_view name = b.substr(at + kEntrySize, name_len);
    if (method != 0 && method != 8) throw fail(fmt::format("record {} uses compression method {}", r, method));
    if (method == 0 && packed != size) throw fail(fmt::format("stored record {} has two sizes", r));
    if (size > kMaxModelFileBytes) throw fail(fmt::format("record {} unpacks to {} bytes", r, size));
    unpacked += size;
    if (unpacked > kMaxModelFileBytes) throw fail("the records unpack to more than the file size limit");
    // the record's own header and its data lie before the directory
    if (local + kLocalSize > dir_offset || U32(b, local) != kLocalHeader)
      throw fail(fmt::format("record {} points outside the file", r));
    const std::size_t data = local + kLocalSize + U16(b, local + 26) + U16(b, local + 28);
    if (data > dir_offset || packed > dir_offset - data)
      throw fail(fmt::format("record {}'s data lies outside the file", r));
    constexpr std::string_view kPickle = "/data.pkl";
    pickle = pickle || name == kPickle.substr(1) ||
             (name.size() > kPickle.size() && name.substr(name.size() - kPickle.size()) == kPickle);
    at = next;
  }
  if (!pickle) throw fail("no data.pkl record");
}

}  // namespace wingman::rl
