// poised itself as the publisher, in a child process: what a user starting it with its
// defaults, or a ROS 2 tool, receives.

#include <gtest/gtest.h>
#include <ifaddrs.h>
#include <net/if.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ipc/telemetry/telemetry_subscriber.hpp"
#include "tests/ipc/child_process.hpp"
#include "tests/ipc/telemetry_test_support.hpp"

namespace poise {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

const std::string kConfigDir = std::string(POISE_SOURCE_DIR) + "/config/";

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The URDF's movable joints, read here from the file itself (not through poise's model).
std::set<std::string> urdf_joint_names() {
  const std::string urdf = read_file(kConfigDir + "robots/tigerbot/tigerbot.urdf");
  std::set<std::string> names;
  const std::regex joint(R"re(<joint\s+name="([^"]+)"\s+type="([^"]+)")re");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint);
       it != std::sregex_iterator(); ++it) {
    if ((*it)[2] != "fixed") names.insert((*it)[1]);
  }
  return names;
}

// config/tigerbot.yaml with absolute paths and the given telemetry file.
std::string poised_config(const std::string& telemetry_yaml) {
  std::istringstream in(read_file(kConfigDir + "tigerbot.yaml"));
  std::string out, line;
  const std::regex path_key(R"re(^(robot|sim|hw|estimator|policy|telemetry):\s*(\S+)(.*)$)re");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, path_key)) {
      const std::string value = m[1] == "telemetry" ? telemetry_yaml : kConfigDir + m[2].str();
      line = m[1].str() + ": " + value;
    }
    out += line + "\n";
  }
  const std::string file = ::testing::TempDir() + "/poised_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(file) << out;
  return file;
}

// With ROS 2 on, poised's first sample (poised waits for this reader before its loop
// starts) and every one after carries the URDF's joint names: never placeholders, never the
// short labels.
TEST(PoisedTelemetry, ros_joint_states_carry_the_urdf_names_in_every_sample) {
  const std::string tel = ::testing::TempDir() + "/tel_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(tel) << "telemetry:\n  domain_id: " << test::test_domain()
                     << "\n  dds_config: " << test::kLoopbackXml
                     << "\n  wait_for_readers_ms: 20000\n"
                        "  ros2: {enabled: true, joint_states: 1, imu: 1, external_torque: 1}\n";
  const std::string cfg = poised_config(tel);

  SubscriberConfig sc = test::sub_config();
  sc.topics.assign(kAllTopics.begin(), kAllTopics.end());
  TelemetrySubscriber sub(sc);
  std::vector<std::vector<std::string>> names;
  uint64_t imu = 0, imu_valid = 0;
  SubscriberHandlers h;
  h.ros_joint_states = [&](const sensor_msgs_msg_dds__JointState_& m) {
    std::vector<std::string> n;
    for (uint32_t i = 0; i < m.name._length; ++i) n.emplace_back(m.name._buffer[i]);
    names.push_back(std::move(n));
  };
  h.ros_imu = [&](const sensor_msgs_msg_dds__Imu_& m) {
    ++imu;
    if (m.orientation_covariance[0] != -1.0) ++imu_valid;
  };
  sub.set_handlers(h);

  test::ChildProcess poised({POISED_BIN, "--config", cfg, "--driver", "sim", "--duration", "1.5"},
                            ::testing::TempDir() + "/poised_ros.out");
  ASSERT_TRUE(poised.started());
  while (!poised.poll_exit()) sub.poll(milliseconds(20));
  sub.poll(milliseconds(200));
  EXPECT_EQ(poised.exit_code(), 0);

  const std::set<std::string> urdf = urdf_joint_names();
  ASSERT_GE(urdf.size(), 12u);  // TigerBot's legs, at least
  ASSERT_GT(names.size(), 1000u);
  // poised waited for this reader, so the samples seen start at (or, where discovery had
  // not finished on the reader's side, within a few cycles of) the first one published.
  EXPECT_LT(sub.stats(TopicId::kRosJointStates).first_seq, 100u);
  for (std::size_t i = 0; i < names.size(); ++i) {
    ASSERT_EQ(names[i].size(), urdf.size()) << "sample " << i;
    EXPECT_EQ(std::set<std::string>(names[i].begin(), names[i].end()), urdf) << "sample " << i;
    EXPECT_EQ(names[i], names[0]) << "sample " << i;
  }
  // The estimator's tilt is an orientation once the IMU is in.
  EXPECT_GT(imu, 1000u);
  EXPECT_GT(imu_valid, imu / 2);
}

bool has_non_loopback_interface() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return false;
  bool found = false;
  for (ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr != nullptr && (a->ifa_flags & IFF_UP) && !(a->ifa_flags & IFF_LOOPBACK) &&
        (a->ifa_addr->sa_family == AF_INET || a->ifa_addr->sa_family == AF_INET6)) {
      found = true;
    }
  }
  freeifaddrs(list);
  return found;
}

// No flags, no environment: poise-monitor finds the same DDS configuration as poised (the
// shipped loopback.xml, by effective_dds_config) on the same domain, and receives its samples
// on a machine whose other interfaces Cyclone's own default would have chosen instead.
TEST(PoisedTelemetry, a_monitor_with_no_flags_sees_poised_started_with_its_defaults) {
  EXPECT_TRUE(has_non_loopback_interface()) << "the case this test is for needs one";
  unsetenv("POISE_DDS_CONFIG");
  unsetenv("CYCLONEDDS_URI");
  const std::string out = ::testing::TempDir() + "/monitor_defaults_" + std::to_string(getpid());
  test::ChildProcess monitor(
      {POISE_MONITOR_BIN, "--plain", "--until-publisher-stops", "--duration", "60"}, out);
  ASSERT_TRUE(monitor.started());
  std::this_thread::sleep_for(seconds(2));  // the monitor's readers are up
  test::ChildProcess poised(
      {POISED_BIN, "--config", kConfigDir + "tigerbot.yaml", "--driver", "sim", "--duration", "3"},
      out + ".poised");
  ASSERT_TRUE(poised.wait(seconds(60)));
  EXPECT_EQ(poised.exit_code(), 0);
  ASSERT_TRUE(monitor.wait(seconds(30)));
  EXPECT_EQ(monitor.exit_code(), 0);
  const std::string text = read_file(out);
  // Summary rows: topic received gaps loss% rate published received%.
  for (const char* topic : {"currents", "commands", "imu", "estimates", "state", "timing"}) {
    const std::regex row(std::string("\\n") + topic +
                         R"re(\s+(\d+)\s+\d+\s+[\d.]+\s+[\d.]+\s+(\d+)\s+([\d.]+))re");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, row)) << topic << " row missing in\n" << text;
    EXPECT_GT(std::stoull(m[1]), 2000u) << topic;
    EXPECT_GE(std::stod(m[3]), 95.0) << topic << ": received % of what poised published";
  }
}

}  // namespace
}  // namespace poise
