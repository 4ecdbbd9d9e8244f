// The .npy writer: the header byte by byte, the values read back by a reader written here
// from the format's specification, and numpy.load itself where python3 has NumPy.
#include "covsim/io/npy.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

// A .npy file as the format defines it: the dict text and the data after the header.
struct Npy {
  std::string dict;
  std::string data;
};

Npy parse(const std::string& bytes) {
  Npy n;
  EXPECT_GE(bytes.size(), 10u);
  if (bytes.size() < 10) return n;
  const std::size_t len = static_cast<unsigned char>(bytes[8]) |
                          (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
  n.dict = bytes.substr(10, len);
  n.data = bytes.substr(10 + len);
  return n;
}

template <typename T>
std::vector<T> values_of(const std::string& data) {
  std::vector<T> v(data.size() / sizeof(T));
  std::memcpy(v.data(), data.data(), v.size() * sizeof(T));
  return v;
}

// A python3 with NumPy: the one on PATH, else the system's (pyenv shims may lack it).
std::string python_with_numpy() {
  for (const char* py : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = std::string(py) + " -c 'import numpy' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return {};
}

class NpyFiles : public ::testing::Test {
 protected:
  const TempDir temp_{"npy_" + test_name()};
  const fs::path dir_ = temp_.path();
};

TEST(NpyHeader, IsVersionOnePaddedToSixtyFourBytes) {
  const std::string h = npy_header("<f8", 3, 4);
  ASSERT_EQ(h.size() % 64, 0u) << h.size();
  EXPECT_EQ(h.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ(h[6], '\x01');  // major version
  EXPECT_EQ(h[7], '\x00');  // minor version
  const std::size_t len = static_cast<unsigned char>(h[8]) |
                          (static_cast<std::size_t>(static_cast<unsigned char>(h[9])) << 8);
  EXPECT_EQ(len + 10, h.size());
  const std::string dict = h.substr(10);
  EXPECT_EQ(dict.rfind("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }", 0), 0u)
      << dict;
  EXPECT_EQ(dict.back(), '\n');
  EXPECT_EQ(dict.find_first_not_of(' ', dict.find('}') + 1), dict.size() - 1)
      << "spaces between the dict and the newline";
}

TEST(NpyHeader, GrowsByWholeBlocksForLongShapes) {
  const std::string h = npy_header("<f4", 123456789012ULL, 987654321098ULL);
  EXPECT_EQ(h.size() % 64, 0u);
  EXPECT_NE(h.find("'shape': (123456789012, 987654321098)"), std::string::npos);
}

TEST_F(NpyFiles, DoublesRoundTrip) {
  const std::vector<double> v = {0.0, -1.5, 1e-300, 3.141592653589793, 1e300, -0.0};
  write_npy(dir_ / "a.npy", v, 2, 3);
  const Npy n = parse(read_file(dir_ / "a.npy"));
  EXPECT_NE(n.dict.find("'descr': '<f8'"), std::string::npos) << n.dict;
  EXPECT_NE(n.dict.find("'shape': (2, 3)"), std::string::npos) << n.dict;
  ASSERT_EQ(n.data.size(), v.size() * sizeof(double));
  const std::vector<double> back = values_of<double>(n.data);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(std::memcmp(&back[i], &v[i], sizeof(double)), 0) << i;  // bit for bit
  }
}

TEST_F(NpyFiles, FloatsAndBytesRoundTrip) {
  const std::vector<float> f = {1.0f, 0.25f, -7.5f, 1e-20f};
  write_npy(dir_ / "f.npy", f, 4, 1);
  const Npy nf = parse(read_file(dir_ / "f.npy"));
  EXPECT_NE(nf.dict.find("'descr': '<f4'"), std::string::npos) << nf.dict;
  EXPECT_NE(nf.dict.find("'shape': (4, 1)"), std::string::npos) << nf.dict;
  EXPECT_EQ(values_of<float>(nf.data), f);
  const std::vector<std::uint8_t> b = {0, 1, 255, 7, 8, 9};
  write_npy(dir_ / "b.npy", b, 3, 2);
  const Npy nb = parse(read_file(dir_ / "b.npy"));
  EXPECT_NE(nb.dict.find("'descr': '|u1'"), std::string::npos) << nb.dict;
  EXPECT_EQ(values_of<std::uint8_t>(nb.data), b);
}

TEST_F(NpyFiles, WrongCountThrowsAndWritesNothing) {
  try {
    write_npy(dir_ / "bad.npy", std::vector<double>(5), 2, 3);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.npy': 5 values for a 2 x 3 array"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(NpyFiles, CoverageMapRowZeroIsTheBottomRow) {
  Grid g;
  g.xmin = -1.0;
  g.ymin = 2.0;
  g.h = 0.5;
  g.nx = 3;
  g.ny = 2;
  const std::vector<float> q = {0, 1, 2, 10, 11, 12};  // cell (ix, iy) holds 10 iy + ix
  write_coverage_npy(dir_ / "q.npy", g, q);
  const Npy n = parse(read_file(dir_ / "q.npy"));
  EXPECT_NE(n.dict.find("'shape': (2, 3)"), std::string::npos) << "(ny, nx): " << n.dict;
  const std::vector<float> back = values_of<float>(n.data);
  ASSERT_EQ(back.size(), 6u);
  EXPECT_EQ(back[0 * 3 + 2], 2.0f) << "[iy 0, ix 2]";
  EXPECT_EQ(back[1 * 3 + 0], 10.0f) << "[iy 1, ix 0]";
  EXPECT_THROW(write_coverage_npy(dir_ / "short.npy", g, {1, 2}), std::invalid_argument);
}

TEST_F(NpyFiles, CoverageGridDescribesTheArrays) {
  Grid g;
  g.xmin = -1.0;
  g.ymin = 2.0;
  g.h = 0.5;
  g.nx = 3;
  g.ny = 2;
  write_coverage_grid(dir_, g, {1, 1, 0, 1, 0, 1}, 3.5);
  const std::string j = read_file(dir_ / kCoverageGridFile);
  for (const char* part :
       {"\"xmin\": -1", "\"ymin\": 2", "\"xmax\": 0.5", "\"ymax\": 3", "\"cell_size\": 0.5",
        "\"nx\": 3", "\"ny\": 2", "\"c_star\": 3.5", "row 0 is y = ymin"}) {
    EXPECT_NE(j.find(part), std::string::npos) << part << " in " << j;
  }
  const Npy m = parse(read_file(dir_ / kCoverageMaskFile));
  EXPECT_NE(m.dict.find("'descr': '|u1'"), std::string::npos) << m.dict;
  EXPECT_NE(m.dict.find("'shape': (2, 3)"), std::string::npos) << m.dict;
  EXPECT_EQ(values_of<std::uint8_t>(m.data), (std::vector<std::uint8_t>{1, 1, 0, 1, 0, 1}));
}

TEST_F(NpyFiles, NumpyLoadsThem) {
  const std::string py = python_with_numpy();
  if (py.empty()) GTEST_SKIP() << "no python3 with NumPy (apt-get install python3-numpy)";
  write_npy(dir_ / "d.npy", std::vector<double>{1.0, 2.5, -3.0, 0.1, 5e-324, 6.0}, 2, 3);
  write_npy(dir_ / "f.npy", std::vector<float>{0.5f, 1.5f, 2.5f}, 1, 3);
  write_npy(dir_ / "b.npy", std::vector<std::uint8_t>{0, 200, 255, 1}, 4, 1);
  const std::string script =
      "import numpy as np, sys\n"
      "d = np.load(sys.argv[1] + '/d.npy')\n"
      "assert d.dtype == np.float64 and d.shape == (2, 3), (d.dtype, d.shape)\n"
      "assert d[0, 1] == 2.5 and d[1, 0] == 0.1 and d[1, 1] == 5e-324 and d[1, 2] == 6.0, d\n"
      "f = np.load(sys.argv[1] + '/f.npy')\n"
      "assert f.dtype == np.float32 and f.shape == (1, 3) and f[0, 2] == 2.5, f\n"
      "b = np.load(sys.argv[1] + '/b.npy')\n"
      "assert b.dtype == np.uint8 and b.shape == (4, 1) and b[1, 0] == 200, b\n"
      "print('ok')\n";
  std::ofstream(dir_ / "check.py") << script;
  const std::string cmd = py + " " + (dir_ / "check.py").string() + " " + dir_.string() + " 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string output;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p) != nullptr) output += buf;
  EXPECT_EQ(::pclose(p), 0) << output;
  EXPECT_EQ(output, "ok\n");
}

}  // namespace
}  // namespace covsim
