// Text helpers (common/text.h): plain numbers, did-you-mean, CSV fields.
#include "common/text.h"

#include <doctest/doctest.h>

namespace rendezvous {
namespace {

TEST_CASE("text: numbers are written as people write them") {
  CHECK(FormatNumber(8.0) == "8");
  CHECK(FormatNumber(0.35) == "0.35");
  CHECK(FormatNumber(-2.5) == "-2.5");
  CHECK(FormatNumber(1e-6) == "1e-06");
  CHECK(FormatNumber(7200.0) == "7200");
}

TEST_CASE("text: did-you-mean finds a close name and nothing for a far one") {
  CHECK(EditDistance("", "abc") == 3);
  CHECK(EditDistance("runn", "run") == 1);
  CHECK(EditDistance("kitten", "sitting") == 3);
  const std::vector<std::string> names = {"run", "map", "bench", "campaign", "launch"};
  CHECK(ClosestMatch("runn", names) == "run");
  CHECK(ClosestMatch("bnech", names) == "bench");
  CHECK(ClosestMatch("frobnicate", names).empty());
  CHECK(ClosestMatch("xy", names).empty());  // Two letters, both wrong: no guess.
  CHECK(DidYouMean("campain", names) == " (did you mean 'campaign'?)");
  CHECK(DidYouMean("zzz", names).empty());
}

TEST_CASE("text: CSV fields are quoted only when they must be (RFC 4180)") {
  CHECK(CsvField("Ring") == "Ring");
  CHECK(CsvField("") == "");
  CHECK(CsvField("Ring, A") == "\"Ring, A\"");
  CHECK(CsvField("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(CsvField("two\nlines") == "\"two\nlines\"");
}

}  // namespace
}  // namespace rendezvous
