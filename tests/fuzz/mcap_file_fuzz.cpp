// libFuzzer harness: the MCAP reader (mcap::Reader, what mcap_player opens). Whatever the bytes, open() and every
// read_chunk() return a Status, allocate no more than the file and the 1 GiB chunk bound allow, and an error names
// what is wrong; every chunk an opened file lists lies inside the file.
#include "fuzz_util.h"

#include <mcap/reader.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = pushflow::fuzz::write_scratch(data, size, ".mcap");
  std::unique_ptr<pushflow::mcap::Reader> reader;
  const pushflow::Status status = pushflow::mcap::Reader::open(path, &reader);
  if (!status.ok()) {
    PUSHFLOW_FUZZ_CHECK(!status.message().empty());
    return 0;
  }
  const pushflow::mcap::Contents& contents = reader->contents();
  std::vector<pushflow::mcap::Message> messages;
  for (size_t i = 0; i < contents.chunks.size(); ++i) {
    PUSHFLOW_FUZZ_CHECK(contents.chunks[i].offset + contents.chunks[i].length <= size);
    const pushflow::Status read = reader->read_chunk(i, &messages);
    PUSHFLOW_FUZZ_CHECK(read.ok() || !read.message().empty());
  }
  PUSHFLOW_FUZZ_CHECK(contents.dropped_bytes <= size);
  return 0;
}
