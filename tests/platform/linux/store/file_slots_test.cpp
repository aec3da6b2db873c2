// The parameter store's slots as files (platform/linux/store; docs/firmware/store.md): the
// atomic replace, a missing folder, an oversized file, and power cuts at many offsets of a
// save's temporary file, each followed by a reboot that must load the old set or the new.
#include "gimbal/platform/linux/file_slots.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gimbal/firmware/store/param_store.hpp"

namespace gimbal::platform::linux_os {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "gimbal-store-XXXXXX").string();
    path = ::mkdtemp(t.data()) != nullptr ? fs::path(t) : fs::path();
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::vector<std::uint8_t> set_of(std::uint8_t seed, std::size_t n) {
  std::vector<std::uint8_t> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = static_cast<std::uint8_t>(seed + i * 13U);
  }
  return p;
}

struct FileLoad {
  fw::StoreLoad info;
  std::vector<std::uint8_t> payload;
};

FileLoad load_dir(const fs::path& dir) {
  FileSlots slots(dir.string());
  fw::ParamStore store(slots);
  std::vector<std::uint8_t> scratch(slots.capacity());
  std::vector<std::uint8_t> out(4096);
  auto r = store.load(scratch, out);
  EXPECT_TRUE(r.has_value());
  FileLoad l{r ? *r : fw::StoreLoad{}, out};
  l.payload.resize(l.info.length);
  return l;
}

bool save_dir(FileSlots& slots, const std::vector<std::uint8_t>& p) {
  fw::ParamStore store(slots);
  std::vector<std::uint8_t> scratch(slots.capacity());
  return store.save(1, p, scratch).has_value();
}

TEST(FileSlots, SavesReplaceTheFilesAndTheNewestLoads) {
  TempDir d;
  ASSERT_FALSE(d.path.empty());
  FileSlots slots(d.path.string());
  EXPECT_FALSE(load_dir(d.path).info.loaded);  // no files: empty slots
  ASSERT_TRUE(save_dir(slots, set_of(1, 200)));
  ASSERT_TRUE(save_dir(slots, set_of(2, 210)));
  ASSERT_TRUE(save_dir(slots, set_of(3, 220)));
  const FileLoad l = load_dir(d.path);
  ASSERT_TRUE(l.info.loaded);
  EXPECT_EQ(l.info.sequence, 3U);
  EXPECT_EQ(l.payload, set_of(3, 220));
  EXPECT_TRUE(fs::exists(slots.slot_path(0)));
  EXPECT_TRUE(fs::exists(slots.slot_path(1)));
  EXPECT_FALSE(fs::exists(d.path / "slot0.tmp"));  // renamed over slot0.bin
}

TEST(FileSlots, AMissingFolderAndAnOversizedFileAreErrorsNotCrashes) {
  FileSlots nowhere("/nonexistent/gimbal-store");
  std::vector<std::uint8_t> buf(16);
  EXPECT_EQ(nowhere.read(0, buf).value(), 0U);  // no file: an empty slot
  EXPECT_EQ(nowhere.write(0, buf).error(), hal::Error::kIo);
  EXPECT_NE(nowhere.last_errno(), 0);
  TempDir d;
  FileSlots slots(d.path.string());
  std::ofstream(slots.slot_path(1), std::ios::binary) << std::string(100, 'x');
  EXPECT_EQ(slots.read(1, buf).error(), hal::Error::kOverflow);
  EXPECT_EQ(slots.read(2, buf).error(), hal::Error::kInvalidArgument);
  // Through the store: the oversized slot is unreadable, the other still loads.
  ASSERT_TRUE(save_dir(slots, set_of(5, 50)));
  const FileLoad l = load_dir(d.path);
  EXPECT_TRUE(l.info.loaded);
}

// A cut at many offsets of the temporary file (every byte of the header, then every 7th, and
// its last byte): each reboot loads the old set, whole; the left-over partial temporary file
// changes nothing, and the next save works.
TEST(FileSlots, APowerCutDuringASaveLeavesTheOldSet) {
  const std::vector<std::uint8_t> older = set_of(1, 400);
  const std::vector<std::uint8_t> old_set = set_of(2, 410);
  const std::vector<std::uint8_t> new_set = set_of(3, 390);
  const std::size_t record = fw::kStoreHeaderBytes + new_set.size();
  std::vector<std::size_t> offsets;
  for (std::size_t cut = 0; cut < record - 1; cut += (cut < fw::kStoreHeaderBytes ? 1 : 7)) {
    offsets.push_back(cut);
  }
  offsets.push_back(record - 1);
  std::size_t cuts = 0;
  for (const std::size_t cut : offsets) {
    TempDir d;
    FileSlots slots(d.path.string());
    ASSERT_TRUE(save_dir(slots, older));
    ASSERT_TRUE(save_dir(slots, old_set));
    slots.cut_after(cut);
    EXPECT_FALSE(save_dir(slots, new_set)) << cut;
    ++cuts;
    const FileLoad l = load_dir(d.path);  // the reboot
    ASSERT_TRUE(l.info.loaded) << cut;
    ASSERT_EQ(l.info.sequence, 2U) << cut;
    ASSERT_EQ(l.payload, old_set) << cut;
    FileSlots after(d.path.string());
    ASSERT_TRUE(save_dir(after, new_set)) << cut;
    ASSERT_EQ(load_dir(d.path).payload, new_set) << cut;
  }
  std::printf("power cuts tried: %zu over a %zu-byte record\n", cuts, record);
  EXPECT_GT(cuts, 70U);
}

}  // namespace
}  // namespace gimbal::platform::linux_os
