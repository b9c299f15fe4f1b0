// Reading OpenCV FileStorage files (YAML, XML, JSON) without trusting OpenCV's YAML parser on
// malformed input (issue 16). OpenCV 4.6's parser does not return when the top-level collection
// ends before the end of its document on anything but `---` or `...` (an indented top-level
// collection followed by a line indented less, or text after a top-level flow collection): it
// steps three characters past the line and loops on whatever its buffer holds. Found by fuzzing
// the classic sign model loader; inputs in `tests/fuzz/regressions/sign_classic_model/hang-*`.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <opencv2/core/persistence.hpp>

namespace auriga::stack::detail {

/// The largest storage file read whole: the uncompressed classic sign model is ~10 MB.
inline constexpr std::size_t kMaxStorageBytes = std::size_t{256} << 20;

/// Throws std::invalid_argument "<source>:<line>:<column>: ..." when `text` holds a NUL byte, is
/// XML (its first character `<`: OpenCV 4.6's XML parser dereferences null on malformed
/// declarations and tags, so the stack reads YAML only), or, read as OpenCV YAML, has a shape
/// OpenCV's parser does not return on (see above); such text is never valid YAML.
void check_opencv_storage_text(std::string_view text, const std::string& source);

/// Opens `file` for reading as OpenCV YAML: a plain file is read whole (at most kMaxStorageBytes),
/// checked as above, and parsed from memory, so the bytes checked are the bytes parsed; a
/// `.yml.gz` / `.yaml.gz` file (decompressed by OpenCV as it parses) is opened by name and cannot
/// be checked (the stack links nothing that inflates); other `.gz` names are refused.
/// Returns fs.isOpened(). Throws std::invalid_argument "<file>: <what>" on a file that cannot be
/// read, is too large or fails the shape check; OpenCV's own errors propagate (cv::Exception).
bool open_storage_for_read(const std::string& file, cv::FileStorage& fs);

}  // namespace auriga::stack::detail
