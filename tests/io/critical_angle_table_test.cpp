// critical_angle.csv reads back what was written, and summary.json's statistics are those of the rows.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "sheetflow/io/critical_angle_table.hpp"
#include "temp_folder.hpp"

namespace sheetflow {
namespace {

CriticalAngleRow row(double gamma2, std::uint64_t seed, double critical, double repose) {
  CriticalAngleRow r;
  r.r2_over_r1 = 0.5;
  r.gamma2_rad = gamma2;
  r.seed = seed;
  r.critical_deg = critical;
  r.failure_deg = critical + 0.1;
  r.repose_deg = repose;
  r.slip_deg = critical - 0.3;
  r.failed = true;
  r.d_n_m = 0.005 + 1e-19 * static_cast<double>(seed);
  r.factors = {0.88, 0.91, 0.79, 0.94, 0.84};
  r.holds = 12;
  r.steps = 123456789;
  r.wall_seconds = 1.0 / 3.0;
  return r;
}

TEST(CriticalAngleTable, RowsReadBackExactly) {
  testing::TempFolder tmp;
  const std::vector<CriticalAngleRow> rows{row(0.0, 1, 17.9, 17.0), row(1.9634954084936207, 2, 27.3, std::nan(""))};
  std::string text = critical_angle_csv_header() + "\n";
  for (const auto& r : rows) text += to_csv_line(r) + "\n";
  std::ofstream(tmp.file("t.csv")) << text;
  const auto back = read_critical_angle_csv(tmp.file("t.csv"));
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->size(), 2u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ((*back)[i].gamma2_rad, rows[i].gamma2_rad);
    EXPECT_EQ((*back)[i].seed, rows[i].seed);
    EXPECT_EQ((*back)[i].critical_deg, rows[i].critical_deg);
    EXPECT_EQ((*back)[i].slip_deg, rows[i].slip_deg);
    EXPECT_EQ((*back)[i].d_n_m, rows[i].d_n_m);
    EXPECT_EQ((*back)[i].steps, rows[i].steps);
    EXPECT_EQ((*back)[i].wall_seconds, rows[i].wall_seconds);
    EXPECT_EQ((*back)[i].factors.krumbein, rows[i].factors.krumbein);
  }
  EXPECT_TRUE(std::isnan((*back)[1].repose_deg));
  EXPECT_FALSE(read_critical_angle_csv(tmp.file("absent.csv")).has_value());
}

TEST(CriticalAngleTable, AFileWrittenBeforeTheSlipColumnIsReadWithoutASlipAngle) {
  testing::TempFolder tmp;
  std::ofstream(tmp.file("old.csv"))
      << "r2_over_r1,gamma2_rad,gamma2_over_pi,seed,critical_angle_deg,failure_angle_deg,repose_angle_deg,failed,"
         "d_n_m,corey,mps,wadell_operational,wadell_true,krumbein,holds,steps,wall_s\n"
         "0.5,0,0,2,17.2,17.3,16.1,1,0.005,1,1,1,1,1,173,11242713,654.5\n";
  const auto back = read_critical_angle_csv(tmp.file("old.csv"));
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->size(), 1u);
  const CriticalAngleRow& r = back->front();
  EXPECT_EQ(r.seed, 2u);
  EXPECT_EQ(r.critical_deg, 17.2);
  EXPECT_EQ(r.repose_deg, 16.1);
  EXPECT_TRUE(std::isnan(r.slip_deg));
  EXPECT_TRUE(r.failed);
  EXPECT_EQ(r.d_n_m, 0.005);
  EXPECT_EQ(r.holds, 173u);
  EXPECT_EQ(r.steps, 11242713u);
  EXPECT_EQ(r.wall_seconds, 654.5);
}

TEST(CriticalAngleTable, SummaryHasTheMeanAndSampleStandardDeviationPerShape) {
  // Critical angles 20, 22, 24: mean 22, sample sd 2. Repose 18, 19 (one repeat without): mean 18.5, sd 0.7071.
  const std::vector<CriticalAngleRow> rows{row(0.0, 1, 20.0, 18.0), row(0.0, 2, 22.0, 19.0),
                                           row(0.0, 3, 24.0, std::nan("")), row(1.0, 1, 30.0, 28.0)};
  const std::string json = critical_angle_summary_json(rows);
  EXPECT_NE(json.find("\"critical_angle_deg\": {\"n\": 3, \"mean\": 22, \"sd\": 2}"), std::string::npos) << json;
  EXPECT_NE(json.find("\"repose_angle_deg\": {\"n\": 2, \"mean\": 18.5, \"sd\": 0.707106781187}"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"critical_angle_deg\": {\"n\": 1, \"mean\": 30, \"sd\": null}"), std::string::npos) << json;
  // Slip angles 0.3 below each critical angle: 19.7, 21.7, 23.7 (sd 2).
  EXPECT_NE(json.find("\"slip_angle_deg\": {\"n\": 3, \"mean\": 21.7, \"sd\": 2}"), std::string::npos) << json;
}

}  // namespace
}  // namespace sheetflow
