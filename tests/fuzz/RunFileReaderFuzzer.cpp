// libFuzzer target: arbitrary bytes written to a scratch .mtprun, opened with RunFileReader and
// every table read. Contract under test: a hostile or damaged run file is refused with an error
// (not SQLite, foreign, damaged, newer, views or triggers), never a crash or hang; one that opens
// reads its records or reports them unreadable.
// Seed corpus: tests/fuzz/corpus/run_file_reader/ (small run files made by RunFileWriter).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "mtp/io/RunFileReader.h"

namespace {

const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("mtp-fuzz-runfile-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  static const std::filesystem::path file = dir / "input.mtprun";
  return file;
}

void removeAll(const std::filesystem::path& p) {
  std::error_code ec;
  for (const char* s : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(p.string() + s, ec);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path& file = scratch();
  removeAll(file);  // no -wal or -shm of the previous input
  {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  {
    auto reader = mtp::RunFileReader::open(file);
    if (reader.ok()) {
      (void)reader->ticks();
      (void)reader->frames();
      (void)reader->targets();
      (void)reader->events();
      const mtp::RunProvenance copy = reader->provenance();
      if (!(copy == reader->provenance())) std::abort();
    } else if (reader.error().message.empty()) {
      std::abort();  // an error says what is wrong
    }
  }
  removeAll(file);
  return 0;
}
