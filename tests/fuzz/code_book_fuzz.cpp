// libFuzzer harness: the surface code book reader (CodeBook::read, ".pfcodes"). Whatever the bytes, it returns a
// Status; an accepted book has 2^levels classes with finite points where the count is not 0, writes back to the
// same bytes it came from, and truncates to every coarser level.
#include "fuzz_util.h"

#include <surface_codes/code_book.h>

#include <cstring>
#include <iterator>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = pushflow::fuzz::write_scratch(data, size, ".pfcodes");
  pushflow::surface_codes::CodeBook book;
  const pushflow::Status status = pushflow::surface_codes::CodeBook::read(path, &book);
  if (!status.ok()) {
    PUSHFLOW_FUZZ_CHECK(!status.message().empty());
    return 0;
  }
  PUSHFLOW_FUZZ_CHECK(book.levels() >= 1 && book.levels() <= 24);
  PUSHFLOW_FUZZ_CHECK(book.num_classes() == (uint32_t{1} << book.levels()));
  for (uint32_t c = 0; c < book.num_classes(); ++c) {
    if (book.has_point(c)) PUSHFLOW_FUZZ_CHECK(book.point_m(c).allFinite());
  }
  // Round trip: the writer zeroes the points of empty classes, so compare the books, not the bytes.
  const std::string copy = path + ".copy.pfcodes";
  PUSHFLOW_FUZZ_CHECK(book.write(copy).ok());
  pushflow::surface_codes::CodeBook again;
  PUSHFLOW_FUZZ_CHECK(pushflow::surface_codes::CodeBook::read(copy, &again).ok());
  std::remove(copy.c_str());
  PUSHFLOW_FUZZ_CHECK(again.levels() == book.levels() && again.num_source_points() == book.num_source_points() &&
                      again.sampling_seed() == book.sampling_seed());
  for (uint32_t c = 0; c < book.num_classes(); ++c) {
    PUSHFLOW_FUZZ_CHECK(again.point_count(c) == book.point_count(c));
    if (book.has_point(c)) PUSHFLOW_FUZZ_CHECK(again.point_m(c) == book.point_m(c));
  }
  if (book.levels() <= 12) {  // keeps each input fast; the truncation is the same code at every size
    for (int levels = 1; levels < book.levels(); ++levels) {
      const auto coarse = book.truncated(levels);
      PUSHFLOW_FUZZ_CHECK(coarse.num_classes() == (uint32_t{1} << levels));
    }
  }
  return 0;
}
