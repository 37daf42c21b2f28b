// Replays the fuzz seed corpus and every past fuzz finding through the fuzz
// targets (tests/fuzz/targets.cpp): what libFuzzer once broke stays fixed.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz/targets.hpp"
#include "helpers.hpp"

namespace fs = std::filesystem;

TEST_CASE("fuzz corpus and past findings replay clean", "[fuzz][bad-input]") {
  std::size_t replayed = 0;
  for (const char* set : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(GEOGRASP_SOURCE_DIR) / "tests" / "fuzz" / set;
    if (!fs::exists(dir)) continue;
    for (const auto& target_dir : fs::directory_iterator(dir)) {
      const fuzz::Target target = fuzz::target(target_dir.path().filename().string());
      REQUIRE(target != nullptr);
      for (const auto& file : fs::directory_iterator(target_dir.path())) {
        std::ifstream in(file.path(), std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), {});
        INFO(file.path().string());
        CHECK_NOTHROW(target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
        ++replayed;
      }
    }
  }
  CHECK(replayed >= 40);
}
