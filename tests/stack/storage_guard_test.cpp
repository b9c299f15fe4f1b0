// OpenCV storage files read without trusting OpenCV 4.6's YAML parser on malformed text (issue 16):
// the shapes it does not return on are refused with file:line:column before it sees them, and
// every well-formed file the stack writes or ships still loads.
#include <chrono>
#include <cstdlib>
#include <future>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "auriga/stack/calibration.hpp"
#include "auriga/stack/signs.hpp"
#include "auriga/stack/signs_classic.hpp"
#include "storage_guard.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using auriga::stack::detail::check_opencv_storage_text;

// Runs `load` on a thread and returns the std::invalid_argument message it threw ("" when it
// returned). OpenCV's parser does not return on these inputs without the guard: a load still
// running after 30 s fails the test and ends the process (the thread cannot be joined).
template <class F>
std::string error_within_time(F load) {
  std::packaged_task<std::string()> task([load] {
    try {
      load();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  });
  auto result = task.get_future();
  std::thread(std::move(task)).detach();
  if (result.wait_for(std::chrono::seconds(30)) != std::future_status::ready) {
    ADD_FAILURE() << "the loader did not return within 30 s";
    std::cerr << "the loader did not return within 30 s: OpenCV's YAML parser is looping\n";
    std::_Exit(1);
  }
  return result.get();
}

fs::path known_hangs() { return auriga::test::source_dir() / "tests/fuzz/regressions/sign_classic_model"; }

TEST(StorageGuard, TheFuzzersHangInputsAreRefusedWithTheirLineAndColumn) {
  // the reduced one: `   - a` (a sequence indented 3) then `Y` at column 0
  const fs::path minimal = known_hangs() / "hang-minimal-sequence-then-bare-scalar.yml";
  const std::string e = error_within_time([&] { auriga::stack::load_classic_sign_model(minimal.string()); });
  EXPECT_NE(e.find(minimal.string() + ":3:1: indented less than the top-level collection above it (column 4)"),
            std::string::npos)
      << e;
  // the 87-byte input libFuzzer found
  const fs::path found = known_hangs() / "hang-timeout-bbe27faf8d73c5713cfe8036fcf685e5e786f106";
  const std::string e2 = error_within_time([&] { auriga::stack::load_classic_sign_model(found.string()); });
  EXPECT_NE(e2.find(found.string() + ":"), std::string::npos) << e2;
  EXPECT_NE(e2.find("not valid YAML"), std::string::npos) << e2;
}

TEST(StorageGuard, EveryLoaderOfOpenCvStorageRefusesTheShape) {
  const fs::path dir = auriga::test::temp_dir("storage_guard");
  const fs::path bad = dir / "bad.yml";
  auriga::test::write_file(bad, "%YAML:1.0\n    - a\n\nY\n");
  const std::string d = error_within_time([&] { auriga::stack::load_sign_distance(bad.string()); });
  EXPECT_NE(d.find(bad.string() + ":4:1:"), std::string::npos) << d;
  const std::string c = error_within_time([&] {
    auriga::stack::CameraModel cam;
    auriga::stack::read_camera_yaml_text("%YAML:1.0\n   - a\nY\n", "camera.yaml", cam);
  });
  EXPECT_NE(c.find("camera.yaml:3:1:"), std::string::npos) << c;
}

TEST(StorageGuard, ADashWhereTheNextDocumentMustStartIsRefused) {
  // OpenCV spins on a '-' that is not '---' after a document's end (found by fuzzing, 2108 bytes)
  const fs::path found = known_hangs() / "hang-timeout-1bbd63edc756f5b5dd263f490f6e0c08327d0e89";
  const std::string e = error_within_time([&] { auriga::stack::load_classic_sign_model(found.string()); });
  EXPECT_NE(e.find(found.string() + ":11:4: a '-' where a new document ('---') must start"), std::string::npos) << e;
  EXPECT_THROW(check_opencv_storage_text("%YAML:1.0\na: 1\n...\n- b\n", "f"), std::invalid_argument);
  // a document ended by '---' is followed by a second '---' in OpenCV's reading
  EXPECT_THROW(check_opencv_storage_text("%YAML:1.0\n---\n   a: 1\n---\n- 2\n", "f"), std::invalid_argument);
}

TEST(StorageGuard, ALoneCarriageReturnIsRefusedSinceOpenCvDropsTheRestOfItsLine) {
  // 139 bytes libFuzzer found (CI, camera_yaml): `...\r\r` then text, then `-` at column 0.
  // OpenCV reads the next line at the `\r`, so the text after it is never seen, and spins on the
  // `-` where the next document must start
  const fs::path found = auriga::test::source_dir() /
                         "tests/fuzz/regressions/camera_yaml/hang-timeout-679488c076e352651246d4fbfac45b9cd88ea59b";
  const std::string e = error_within_time([&] {
    auriga::stack::CameraModel cam;
    auriga::stack::read_camera_yaml_text(auriga::test::read_file(found), found.string(), cam);
  });
  EXPECT_NE(e.find(found.string() + ":3:4: a carriage return inside a line"), std::string::npos) << e;
  // the shape reduced: without the guard OpenCV 4.6 never returns on it
  EXPECT_THROW(check_opencv_storage_text("%YAML:1.0\n- a\n...\rx\n-\n", "f"), std::invalid_argument);
  EXPECT_THROW(check_opencv_storage_text("%YAML:1.0\na: 1\rb: 2\n", "f"), std::invalid_argument);
  EXPECT_NO_THROW(check_opencv_storage_text("%YAML:1.0\r\na: 1\r\n", "f"));
  EXPECT_NO_THROW(check_opencv_storage_text("%YAML:1.0\na: 1\r", "f"));  // a last line ended by \r alone
}

TEST(StorageGuard, ABracketInsideAFlowScalarDoesNotNest) {
  // 169 bytes libFuzzer found (CI, camera_yaml, seed 1): `[-a...[b...%]A: -[-...` : for OpenCV the
  // `[` inside the scalar is a character and the first `]` closes the collection; the text after
  // it then spins OpenCV's top-level loop
  const fs::path found = auriga::test::source_dir() /
                         "tests/fuzz/regressions/camera_yaml/hang-timeout-a8481edd6b961a8113a168775d7ce0480c1db70b";
  const std::string e = error_within_time([&] {
    auriga::stack::CameraModel cam;
    auriga::stack::read_camera_yaml_text(auriga::test::read_file(found), found.string(), cam);
  });
  EXPECT_NE(e.find("text after the top-level flow collection"), std::string::npos) << e;
  EXPECT_THROW(check_opencv_storage_text("%YAML:1.0\n[a[b]\nA: -x\n", "f"), std::invalid_argument);
  EXPECT_NO_THROW(check_opencv_storage_text("%YAML:1.0\n[a, [b, {c: 'x]'}], \"y]\"]\n", "f"));
  EXPECT_NO_THROW(check_opencv_storage_text("%YAML:1.0\n{a: [1, 2], b: {c: d}}\n", "f"));
}

TEST(StorageGuard, ANulByteIsRefusedBeforeOpenCvsXmlParserDereferencesNull) {
  // 24 bytes libFuzzer found: an XML header with two NULs in it; OpenCV 4.6 crashes (SEGV) on it
  const fs::path found = auriga::test::source_dir() /
                         "tests/fuzz/regressions/sign_classic_model/crash-xml-nul-72f8cecea9431bcb5bd772ce99cab3d727181570";
  try {
    auriga::stack::load_classic_sign_model(found.string());
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(found.string() + ":1:14: a NUL byte"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_opencv_storage_text(std::string_view("%YAML:1.0\na: 1\0\n", 17), "f"), std::invalid_argument);
}

TEST(StorageGuard, ATypeTagBeforeTheTopLevelCollectionMovesItsColumn) {
  // libFuzzer (camera_yaml, minimized to 25 bytes): the map after `!A ` starts at column 4, so
  // `-d` at column 1 ends it on a shape OpenCV never returns on
  const std::string e = error_within_time([] {
    auriga::stack::CameraModel cam;
    auriga::stack::read_camera_yaml_text("%YAML:1.0\n---\n!A A:d\n-d\n-", "camera.yaml", cam);
  });
  EXPECT_NE(e.find("camera.yaml:4:1: indented less than the top-level collection above it (column 4)"), std::string::npos)
      << e;
  const fs::path found = auriga::test::source_dir() / "tests/fuzz/regressions/camera_yaml/hang-type-tag-6b5bc044c9b5d277f7d6207a2fd646ce3d094e88";
  const std::string f = error_within_time([&] {
    auriga::stack::CameraModel cam;
    auriga::stack::read_camera_yaml(found.string(), cam);
  });
  EXPECT_NE(f.find(found.string() + ":4:5: text after the top-level flow collection"), std::string::npos) << f;
  // a tag on its own line, the collection below it
  EXPECT_THROW(check_opencv_storage_text("%YAML:1.0\n!!opencv-matrix\n   rows: 1\ncols: 1\n", "f"), std::invalid_argument);
  EXPECT_NO_THROW(check_opencv_storage_text("%YAML:1.0\n--- !!opencv-matrix\nrows: 1\ncols: 1\n", "f"));
}

TEST(StorageGuard, XmlIsRefusedSinceOpenCvsXmlParserCrashesOnMalformedFiles) {
  // libFuzzer's finds: `<?xml ve` (9 bytes) and a second declaration in a tag: SEGV inside OpenCV
  const fs::path regressions = auriga::test::source_dir() / "tests/fuzz/regressions";
  const fs::path decl = regressions / "sign_distance/crash-xml-declaration-3b1e67fe061db51c67baa85da36385c1e35ce530";
  const fs::path tag = regressions / "sign_classic_model/crash-xml-tag-fdd16aa6d2bad0aed574ce5cd8dcfa79c32450c1";
  const std::string d = error_within_time([&] { auriga::stack::load_sign_distance(decl.string()); });
  EXPECT_NE(d.find(decl.string() + ":1:1: an XML file: the stack reads OpenCV YAML storage only"), std::string::npos) << d;
  const std::string t = error_within_time([&] { auriga::stack::load_classic_sign_model(tag.string()); });
  EXPECT_NE(t.find(tag.string() + ":1:1: an XML file"), std::string::npos) << t;
  // even a well-formed one, and a compressed one by its name
  EXPECT_THROW(check_opencv_storage_text("  <?xml version=\"1.0\"?>\n<opencv_storage/>\n", "f"), std::invalid_argument);
  const fs::path dir = auriga::test::temp_dir("storage_guard_xml");
  auriga::test::write_file(dir / "m.xml.gz", "not even gzip");
  const std::string g = error_within_time([&] { auriga::stack::load_sign_distance((dir / "m.xml.gz").string()); });
  EXPECT_NE(g.find("must be .yml.gz or .yaml.gz"), std::string::npos) << g;
}

TEST(StorageGuard, TextAfterATopLevelFlowCollectionIsRefused) {
  EXPECT_THROW(check_opencv_storage_text("%YAML:1.0\n[1, 2]\nY\n", "f"), std::invalid_argument);
  EXPECT_THROW(check_opencv_storage_text("%YAML:1.0\n--- [1, 2] x\n", "f"), std::invalid_argument);
  try {
    check_opencv_storage_text("%YAML:1.0\n---\n[1,\n  \"]\", 2]\n\n  Y: 1\n", "f.yml");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("f.yml:6:3: text after the top-level flow collection"), std::string::npos)
        << e.what();
  }
}

TEST(StorageGuard, WellFormedShapesPass) {
  for (const char* text : {
           "%YAML:1.0\n---\nkind: a\nlist:\n   - 1\n   - [1, 2,\n  3]\nm: {a: 1}\n",
           "%YAML:1.0\n   a: 1\n   b: 2\n",                    // an indented top-level map alone
           "%YAML:1.0\n   a: 1\n# a comment\n\n...\n",         // ended by `...`
           "%YAML:1.0\n---\na: 1\n...\n---\nb: 2\n",            // two documents, as OpenCV appends them
           "%YAML:1.0\na: 1\n...\n%YAML:1.0\n---\n- b\n",         // a directive between them
           "%YAML:1.0\r\n---\r\na: 1\r\n   \r\nb: [1]\r\n",     // CRLF
           "%YAML:1.0\n--- {a: 1} # c\n...\n",                  // a flow document
           "%YAML:1.0\n{\"a\": 1}\n",
           ""}) {
    EXPECT_NO_THROW(check_opencv_storage_text(text, "f")) << text;
  }
}

TEST(StorageGuard, TheShippedModelsStillLoad) {
  const fs::path models = auriga::test::source_dir() / "stack/models";
  const auto classic = auriga::stack::load_classic_sign_model((models / "signs_classic.yml.gz").string());
  EXPECT_EQ(classic.names.size(), 12u);
  const auto distance = auriga::stack::load_sign_distance((models / "sign_distance.yml").string());
  (void)distance;
}

TEST(StorageGuard, AMissingFileIsAClearError) {
  EXPECT_THROW(auriga::stack::load_sign_distance("/nonexistent/sign_distance.yml"), std::invalid_argument);
}

}  // namespace
