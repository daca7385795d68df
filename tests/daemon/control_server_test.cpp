// The control socket over a real Unix socket in a temporary folder: one JSON object per line
// each way, errors for malformed requests, the line cap, watch streaming, the socket mode.
#include "gazed/daemon/control_server.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

namespace gazed::daemon {
namespace {

namespace asio = boost::asio;
using local = asio::local::stream_protocol;
using nlohmann::json;

class ControlServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("gazed-ctl-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    std::filesystem::create_directories(dir_);
    settings_.path = (dir_ / "gazed.sock").string();
    settings_.max_line_bytes = 256;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void start_server() {
    server_ = std::make_unique<ControlServer>(
        io_, settings_,
        [this](const json& request) {
          ++handled_;
          if (request["cmd"] == "echo") return json{{"ok", true}, {"echo", request}};
          return json{{"ok", false}, {"error", "unknown command " + request["cmd"].dump()}};
        },
        [this] { return json{{"state", "stabilizing"}, {"n", ++status_calls_}}; });
    ASSERT_FALSE(server_->start());
    thread_ = std::thread([this] { io_.run(); });
  }

  void stop_server() {
    asio::post(io_, [this] {
      server_->stop();
      io_.stop();
    });
    if (thread_.joinable()) thread_.join();
  }

  /// Sends raw bytes and reads `lines` reply lines (blocking client, as gazectl is).
  std::vector<json> exchange(const std::string& bytes, int lines) {
    asio::io_context client_io;
    local::socket s(client_io);
    s.connect(local::endpoint(settings_.path));
    asio::write(s, asio::buffer(bytes));
    std::vector<json> replies;
    std::string buf;
    while (static_cast<int>(replies.size()) < lines) {
      boost::system::error_code ec;
      const std::size_t n = asio::read_until(s, asio::dynamic_buffer(buf), '\n', ec);
      if (ec) break;
      replies.push_back(json::parse(buf.substr(0, n - 1)));
      buf.erase(0, n);
    }
    return replies;
  }

  static inline int counter_ = 0;
  std::filesystem::path dir_;
  ControlServer::Settings settings_;
  asio::io_context io_;
  std::unique_ptr<ControlServer> server_;
  std::thread thread_;
  std::atomic<int> handled_{0};
  std::atomic<int> status_calls_{0};
};

TEST_F(ControlServerTest, SocketHasTheConfiguredMode) {
  start_server();
  struct stat st {};
  ASSERT_EQ(::stat(settings_.path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0660u);
  stop_server();
  EXPECT_FALSE(std::filesystem::exists(settings_.path)) << "stop() removes the socket file";
}

TEST_F(ControlServerTest, RequestsAreAnsweredInOrderOnePerLine) {
  start_server();
  const auto replies = exchange("{\"cmd\":\"echo\",\"i\":1}\n{\"cmd\":\"echo\",\"i\":2}\r\n", 2);
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[0]["echo"]["i"], 1);
  EXPECT_EQ(replies[1]["echo"]["i"], 2);
  stop_server();
}

TEST_F(ControlServerTest, MalformedRequestsGetAnErrorNamingTheProblemAndTheConnectionLives) {
  start_server();
  const auto replies = exchange("not json\n[1,2]\n{\"nocmd\":1}\n{\"cmd\":\"echo\"}\n", 4);
  ASSERT_EQ(replies.size(), 4u);
  EXPECT_FALSE(replies[0]["ok"]);
  EXPECT_NE(replies[0]["error"].get<std::string>().find("not a JSON object"), std::string::npos);
  EXPECT_FALSE(replies[1]["ok"]);
  EXPECT_NE(replies[2]["error"].get<std::string>().find("cmd"), std::string::npos);
  EXPECT_TRUE(replies[3]["ok"]);
  EXPECT_EQ(handled_, 1) << "only the well-formed request reaches the handler";
  stop_server();
}

TEST_F(ControlServerTest, AnOverlongLineIsRefusedAndTheConnectionClosed) {
  start_server();
  const auto replies = exchange(std::string(1000, 'x') + "\n", 2);
  ASSERT_EQ(replies.size(), 1u) << "one error, then the server closes";
  EXPECT_FALSE(replies[0]["ok"]);
  EXPECT_NE(replies[0]["error"].get<std::string>().find("256"), std::string::npos);
  EXPECT_EQ(handled_, 0);
  // The server still serves others.
  EXPECT_TRUE(exchange("{\"cmd\":\"echo\"}\n", 1).at(0)["ok"]);
  stop_server();
}

TEST_F(ControlServerTest, WatchStreamsStatusAndRefusesABadRate) {
  start_server();
  const auto refused = exchange("{\"cmd\":\"watch\",\"rate_hz\":0}\n", 1);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_FALSE(refused[0]["ok"]);
  const auto stream = exchange("{\"cmd\":\"watch\",\"rate_hz\":40}\n", 3);
  ASSERT_EQ(stream.size(), 3u);
  for (const auto& s : stream) {
    EXPECT_TRUE(s["ok"]);
    EXPECT_EQ(s["state"], "stabilizing");
  }
  EXPECT_LT(stream[0]["n"].get<int>(), stream[2]["n"].get<int>());
  stop_server();
}

}  // namespace
}  // namespace gazed::daemon
