// The sizes file of size_distribution = "file": one positive diameter per row under a `diameter_m` header,
// and a message naming file and line for anything else.
#include "sheetflow/io/sizes_csv.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "temp_folder.hpp"

namespace sheetflow {
namespace {

using testing::TempFolder;
using testing::write_text;

// The error message of reading `text` as a sizes file named sizes.csv, or "" when it reads.
std::string sizes_error(const TempFolder& tmp, const std::string& text) {
  write_text(tmp.path() / "sizes.csv", text);
  try {
    read_sizes_csv(tmp.file("sizes.csv"));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SizesCsv, ReadsTheDiameterColumnSkippingCommentsAndBlankLines) {
  TempFolder tmp;
  write_text(tmp.path() / "sizes.csv",
             "# sieve analysis\n\nsample, diameter_m ,mass_g\nA,0.0011,3\n  \nB, 0.00093 ,4\r\n# end\nC,1.25e-3,1\n");
  EXPECT_EQ(read_sizes_csv(tmp.file("sizes.csv")), (std::vector<double>{0.0011, 0.00093, 1.25e-3}));
}

TEST(SizesCsv, HeaderWithoutDiameterColumnIsRefusedWithFileAndLine) {
  TempFolder tmp;
  const std::string m = sizes_error(tmp, "# comment\ndiameter\n0.001\n");
  EXPECT_NE(m.find(tmp.file("sizes.csv") + ":2: "), std::string::npos) << m;
  EXPECT_NE(m.find("`diameter_m`"), std::string::npos) << m;
}

TEST(SizesCsv, BadValuesAreRefusedWithFileAndLine) {
  TempFolder tmp;
  const std::string file = tmp.file("sizes.csv");
  const struct {
    const char* what;
    std::string text;
    std::string part;
  } cases[] = {
      {"NaN", "diameter_m\n0.001\nnan\n", file + ":3: `nan` is not a positive finite diameter"},
      {"infinity", "diameter_m\ninf\n", file + ":2: `inf` is not a positive finite diameter"},
      {"negative", "diameter_m\n0.001\n0.002\n-0.001\n", file + ":4: `-0.001` is not a positive"},
      {"zero", "diameter_m\n0\n", file + ":2: `0` is not a positive"},
      {"non-number", "diameter_m\nabout 1 mm\n", file + ":2: `about 1 mm` is not a positive"},
      {"trailing text", "diameter_m\n0.001m\n", file + ":2: `0.001m` is not a positive"},
      {"empty cell", "id,diameter_m\n1,\n", file + ":2: row has no `diameter_m` value"},
      {"short row", "id,diameter_m\n1\n", file + ":2: row has no `diameter_m` value"},
      {"empty file", "", file + ": no diameters found"},
      {"header only", "diameter_m\n\n# nothing\n", file + ": no diameters found"},
  };
  for (const auto& c : cases) {
    const std::string m = sizes_error(tmp, c.text);
    EXPECT_NE(m.find(c.part), std::string::npos) << c.what << ": got \"" << m << "\"";
  }
}

TEST(SizesCsv, MissingFileIsRefusedNamingIt) {
  TempFolder tmp;
  try {
    read_sizes_csv(tmp.file("absent.csv"));
    FAIL() << "read a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.csv: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sheetflow
