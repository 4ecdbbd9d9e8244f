// frames/index.csv: its rows and file names, and that it only ever appears complete.
#include "covsim/io/frame_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

class FrameIndexFile : public ::testing::Test {
 protected:
  const TempDir temp_{"frame_index_" + test_name()};
  // Not created: the tests see what FrameIndex creates.
  const fs::path dir_ = temp_.path() / "index";
};

TEST(FrameIndexNames, PointAtThePngsTheVideoOrNothing) {
  EXPECT_EQ(robot_frame_file(2, 17, true, true), "robot_2/000017.png");
  EXPECT_EQ(robot_frame_file(2, 17, false, true), "../video/robots.mp4");
  EXPECT_EQ(robot_frame_file(2, 17, false, false), "");
  EXPECT_EQ(robot_depth_file(11, 1234567), "robot_11_depth/1234567.png");
}

TEST(FrameIndexRows, AreLosslessInTheHeadersOrder) {
  FrameIndexRow r;
  r.frame = 4;
  r.t = 0.4;
  r.robot = 1;
  r.pose = Pose{1.0 / 3.0, -2.5, 3.141592653589793};
  r.file = "robot_1/000004.png";
  r.depth = "robot_1_depth/000004.png";
  EXPECT_EQ(format_frame_index_row(r),
            "4,0.4,1,0.3333333333333333,-2.5,3.141592653589793,robot_1/000004.png,"
            "robot_1_depth/000004.png");
  EXPECT_EQ(std::string(kFrameIndexHeader), "frame,t,robot,x,y,theta,file,depth");
}

TEST_F(FrameIndexFile, AppearsWholeAtClose) {
  const fs::path file = dir_ / "frames" / "index.csv";
  {
    FrameIndex index(file);
    for (int k = 0; k < 2; ++k) {
      for (int i = 0; i < 3; ++i) {
        index.row(
            {k, 0.5 * k, i, Pose{1.0 * i, 2.0, 0.0}, robot_frame_file(i, k, true, false), ""});
      }
    }
    EXPECT_FALSE(fs::exists(file)) << "not before close";
    EXPECT_EQ(index.rows(), 6u);
    index.close();
    index.close();  // a no-op
    EXPECT_THROW(index.row({}), std::runtime_error);
  }
  const std::string text = read_file(file);
  EXPECT_EQ(text.rfind(std::string(kFrameIndexHeader) + "\n0,0,0,0,2,0,robot_0/000000.png,\n", 0),
            0u)
      << text;
  EXPECT_NE(text.find("\n1,0.5,2,2,2,0,robot_2/000001.png,\n"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 7);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "frames"), fs::directory_iterator()), 1)
      << "only index.csv";
}

TEST_F(FrameIndexFile, LeavesNothingWhenNotClosed) {
  {
    FrameIndex index(dir_ / "index.csv");
    index.row({0, 0.0, 0, Pose{}, "robot_0/000000.png", ""});
  }
  EXPECT_TRUE(fs::is_empty(dir_)) << "an index that did not close is no index";
}

TEST_F(FrameIndexFile, RefusesNamesThatWouldBreakTheCsv) {
  FrameIndex index(dir_ / "index.csv");
  EXPECT_THROW(index.row({0, 0.0, 0, Pose{}, "a,b.png", ""}), std::invalid_argument);
  EXPECT_EQ(index.rows(), 0u);
}

TEST_F(FrameIndexFile, UnwritableFolderThrowsNamingTheFile) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "blocker") << "a file where the folder should be";
  try {
    FrameIndex index(dir_ / "blocker" / "index.csv");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("index.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace covsim
