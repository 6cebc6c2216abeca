// Fuzzes the TOML spec parser (parse_spec_text). A spec that parses must also survive the round
// trip that every .vtu relies on to be regenerable: spec_to_toml, parsed again, gives the same
// text. A failure there is a crash on purpose, so the fuzzer keeps the input.
#include <cstdio>
#include <cstdlib>

#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  spacemesh::SpaceSpec spec;
  try {
    spec = spacemesh::parse_spec_text(text, "fuzz.toml");
  } catch (const spacemesh::Error&) {
    return 0;
  }
  const std::string written = spacemesh::spec_to_toml(spec);
  try {
    const std::string again = spacemesh::spec_to_toml(spacemesh::parse_spec_text(written, "again"));
    if (again != written) {
      std::fprintf(stderr, "spec round trip changed the text:\n%s\n---\n%s\n", written.c_str(),
                   again.c_str());
      std::abort();
    }
  } catch (const spacemesh::Error& e) {
    std::fprintf(stderr, "spec_to_toml wrote a spec that does not parse: %s\n%s\n", e.what(),
                 written.c_str());
    std::abort();
  }
  return 0;
}
