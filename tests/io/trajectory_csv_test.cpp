#include "uavplan/formats/trajectory_csv.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <sstream>
#include <string>

#include "uavplan/core/input_error.hpp"

namespace uavplan {
namespace {

Trajectory parse(const std::string& text) {
  std::istringstream in(text);
  return parse_trajectory_csv(in, "test.csv");
}

void expect_csv_error(const std::string& text, const std::string& field, const std::string& reason) {
  try {
    parse(text);
    FAIL() << "accepted:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.csv");
    EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
  }
}

TEST(TrajectoryCsv, ReadsPointsAndExtraColumns) {
  const Trajectory t = parse("x,y,z,t,yaw\n1,2,3,0,0.5\r\n4.5,-6,7e2,1.25,-1\n");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.points[1], Vec3(4.5, -6, 700));
  ASSERT_EQ(t.extra_columns.size(), 2u);
  EXPECT_EQ(t.extra_columns[1], "yaw");
  EXPECT_EQ(t.extra(1, 0), 1.25);
  EXPECT_EQ(t.extra(0, 1), 0.5);
}

TEST(TrajectoryCsv, AcceptsMissingFinalNewlineAndBlankLines) {
  const Trajectory t = parse("\nx,y,z\n\n1,2,3\n4,5,6");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.points[1], Vec3(4, 5, 6));
}

TEST(TrajectoryCsv, RoundTripsExactly) {
  Trajectory t;
  t.points = {{0.1, 1.0 / 3.0, 2e-300}, {12345.678901234567, -0.0, 1e300}};
  t.extra_columns = {"t"};
  t.extra_values = {std::numeric_limits<double>::denorm_min(), 42.0};
  std::stringstream s;
  format_trajectory_csv(s, t);
  const Trajectory back = parse_trajectory_csv(s, "round-trip");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.points[0], t.points[0]);
  EXPECT_EQ(back.points[1], t.points[1]);
  EXPECT_EQ(back.extra_columns, t.extra_columns);
  EXPECT_EQ(back.extra_values, t.extra_values);
}

TEST(TrajectoryCsv, FileRoundTrip) {
  const auto dir = std::filesystem::temp_directory_path() / "uavplan_csv_test";
  std::filesystem::create_directories(dir);
  Trajectory t;
  t.points = {{1, 2, 3}, {4, 5, 6}};
  write_trajectory_csv(dir / "t.csv", t);
  EXPECT_EQ(read_trajectory_csv(dir / "t.csv").points, t.points);
  std::filesystem::remove_all(dir);
}

TEST(TrajectoryCsv, RejectsBadHeader) {
  expect_csv_error("a,b,c\n1,2,3\n", "header", "x,y,z");
  expect_csv_error("x,y\n1,2\n", "header", "x,y,z");
  expect_csv_error("y,x,z\n1,2,3\n", "header", "x,y,z");
  expect_csv_error("1,2,3\n4,5,6\n", "header", "x,y,z");
}

TEST(TrajectoryCsv, RejectsExtraColumnsWithoutANameOrWithAnothersName) {
  expect_csv_error("x,y,z,\n1,2,3,4\n", "header, column 4", "no name");
  expect_csv_error("x,y,z,t, \n1,2,3,4,5\n", "header, column 5", "no name");
  expect_csv_error("x,y,z,t,t\n1,2,3,4,5\n", "header, column 5", "'t' repeats column 4");
  expect_csv_error("x,y,z,x\n1,2,3,4\n", "header, column 4", "'x' repeats column 1");
}

TEST(TrajectoryCsv, RejectsWrongColumnCount) {
  expect_csv_error("x,y,z\n1,2,3\n4,5\n", "line 3", "expected 3 columns, found 2");
  expect_csv_error("x,y,z,t\n1,2,3,4,5\n", "line 2", "expected 4 columns, found 5");
}

TEST(TrajectoryCsv, RejectsNonFiniteValues) {
  expect_csv_error("x,y,z\n1,nan,3\n", "line 2, column y", "not finite");
  expect_csv_error("x,y,z\n1,2,inf\n", "line 2, column z", "not finite");
  expect_csv_error("x,y,z,t\n1,2,3,-inf\n", "column t", "not finite");
}

TEST(TrajectoryCsv, RejectsNonNumbers) {
  expect_csv_error("x,y,z\n1,two,3\n", "line 2, column y", "not a number");
  expect_csv_error("x,y,z\n1,2,3m\n", "column z", "not a number");
  expect_csv_error("x,y,z\n1,,3\n", "column y", "not a number");
}

TEST(TrajectoryCsv, RejectsEmptyInput) {
  expect_csv_error("", "header", "empty");
  expect_csv_error("\n\n", "header", "empty");
  expect_csv_error("x,y,z\n", "rows", "no waypoints");
}

TEST(TrajectoryCsv, MissingFileIsAnInputError) {
  EXPECT_THROW(read_trajectory_csv("/nonexistent/dir/t.csv"), InputError);
}

}  // namespace
}  // namespace uavplan
