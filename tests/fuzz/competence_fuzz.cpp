// Fuzzes the competence loader (parseCompetenceText: the JSON text of a competence file, issue 7).
// Bad input must end in gp::Error; anything else (a crash, a sanitizer report, another exception)
// is a finding. A competence that loads must survive the round trip saving relies on: its
// canonical JSON parses back to an equal competence with the same canonical JSON, and every
// parameter's starting value lies inside its designer's range.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "agents/competence/competence.h"
#include "comms/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  gp::Competence c;
  try {
    c = gp::parseCompetenceText(text, "fuzz.json");
  } catch (const gp::Error&) {
    return 0;
  }
  const nlohmann::json once = gp::competenceToJson(c);
  const gp::Competence back = gp::parseCompetence(once, "round-trip.json");
  if (!(back == c) || gp::competenceToJson(back) != once) {
    std::fprintf(stderr, "round trip changed the competence:\n%s\n", once.dump().c_str());
    std::abort();
  }
  for (size_t p = 0; p < c.periods.size(); ++p)
    for (const auto& spec : gp::competenceParams())
      for (size_t k = 0; k < (spec.perContact ? c.contacts.size() : 1); ++k) {
        const std::string contact = spec.perContact ? c.contacts[k].name : std::string();
        const gp::ParamConstraint con = c.constraint(static_cast<int>(p), spec.name, contact);
        const double v = con.startValue(spec.def);
        if (!(v >= spec.min && v <= spec.max) || (con.min && v < *con.min) || (con.max && v > *con.max)) {
          std::fprintf(stderr, "start value %g of %s outside its range\n", v, spec.name);
          std::abort();
        }
      }
  return 0;
}
