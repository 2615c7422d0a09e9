// Loading ground truth and estimates from the files the simulator and the recorder write.
#include "eval/inputs.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

namespace frlio::eval {
namespace {

class InputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per process: ctest runs these tests in parallel, each in its own process.
    dir_ = std::filesystem::temp_directory_path() /
           ("frlio_eval_inputs_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // An estimate from a TUM file and its odometry CSV, both written from text.
  Estimate load_with_csv(const std::string& tum_text, const std::string& csv_text) {
    return load_estimate({write("est.tum", tum_text), "", "", write("odometry.csv", csv_text)});
  }
  std::filesystem::path dir_;
};

TEST_F(InputsTest, SimulatorGroundTruthFiles) {
  // Column names as docs/sim.md documents ground_truth_velocity.csv.
  const std::string tum = write("gt.tum", "1.0 0 0 0 0 0 0 1\n1.005 0.01 0 0 0 0 0 1\n");
  const std::string csv =
      write("v.csv",
            "t,v_i_x,v_i_y,v_i_z,omega_i_x,omega_i_y,omega_i_z,v_w_x,v_w_y,v_w_z\n"
            "1.0,2,0,0,0,0,0.5,2,0,0\n1.005,2,0.1,0,0,0,0.5,2,0.1,0\n");
  const GroundTruth gt = load_ground_truth({tum, "", csv});
  ASSERT_EQ(gt.poses.size(), 2u);
  ASSERT_EQ(gt.velocity.size(), 2u);
  EXPECT_EQ(gt.velocity[1].t_ns, 1'005'000'000);
  EXPECT_EQ(gt.velocity[1].v_b, Eigen::Vector3d(2, 0.1, 0));
  EXPECT_EQ(gt.velocity[0].w_b, Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(gt.velocity[1].v_w, Eigen::Vector3d(2, 0.1, 0));
}

TEST_F(InputsTest, EstimateVelocityCsvWithRawAndReceiveTimes) {
  const Estimate est = load_with_csv("2 0 0 0 0 0 0 1\n",
                                     "t_ns,x,vx,vy,vz,vx_raw,vy_raw,vz_raw,recv_t_ns\n"
                                     "2000000000,0,1,2,3,4,5,6,2000100000\n");
  EXPECT_EQ(est.label, "est");
  ASSERT_EQ(est.velocity.size(), 1u);
  EXPECT_EQ(est.velocity[0].v_b, Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(est.velocity_raw.size(), 1u);
  EXPECT_EQ(est.velocity_raw[0].v_b, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(est.receive_stamps_ns, (std::vector<int64_t>{2'000'100'000}));
  EXPECT_TRUE(est.corrections.empty());  // no correction_age_s column
}

TEST_F(InputsTest, CorrectionAgesNameTheAnchorEachOutputStandsOn) {
  const Estimate est = load_with_csv("2 0 0 0 0 0 0 1\n2.005 0 0 0 0 0 0 1\n",
                                     "t_ns,vx,vy,vz,correction_age_s\n"
                                     "2000000000,0,0,0,0.1\n2005000000,0,0,0,nan\n");
  ASSERT_EQ(est.corrections.size(), 1u);  // a non-finite age names no anchor
  EXPECT_EQ(est.corrections[0].t_ns, 2'000'000'000);
  EXPECT_EQ(est.corrections[0].anchor_t_ns, 1'900'000'000);
}

TEST_F(InputsTest, MissingColumnsNameTheFileAndColumns) {
  const std::string csv = write("bad.csv", "t,speed\n1,2\n");
  try {
    (void)load_true_velocity_csv(csv);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv: no body-velocity columns"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("t, speed"), std::string::npos);
  }
  EstimateSource bad;
  bad.path = write("x.tum", "1 0 0 0 0 0 0\n");
  EXPECT_THROW(load_estimate(bad), std::runtime_error);
}

}  // namespace
}  // namespace frlio::eval
