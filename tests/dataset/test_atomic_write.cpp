// Atomic writes (dataset/atomic_write.hpp): a file appears whole under its
// final name or not at all, also when it is made as it is written.
#include <filesystem>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "core/input_error.hpp"
#include "dataset/atomic_write.hpp"
#include "support/io_fixture.hpp"

namespace fs = std::filesystem;
using iotest::TempDir;

TEST_CASE("write_stream_atomic: the whole text or nothing under the final name") {
  TempDir d;
  const std::string path = (d.path / "out.json").string();
  pushview::write_stream_atomic(path, [](std::ostream& o) { o << "{\n" << std::string(100000, 'x') << "\n}\n"; });
  CHECK(fs::file_size(path) == 100005);

  // A writer that fails part-way leaves the earlier file as it was, and no
  // temporary file behind.
  CHECK_THROWS_AS(pushview::write_stream_atomic(path,
                                                [](std::ostream& o) {
                                                  o << "half";
                                                  throw std::runtime_error("stop");
                                                }),
                  std::runtime_error);
  CHECK(fs::file_size(path) == 100005);
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d.path)) ++files;
  CHECK(files == 1);

  // An unwritable directory is an InputError naming the file.
  const std::string bad = (d.path / "out.json" / "inner.txt").string();
  try {
    pushview::write_stream_atomic(bad, [](std::ostream& o) { o << "x"; });
    FAIL("no error");
  } catch (const pushview::InputError& e) {
    CHECK(e.file() == bad);
  }
}
