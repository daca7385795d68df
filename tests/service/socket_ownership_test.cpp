// ControlServer::start and the path it binds: a socket another server listens on is refused
// (naming the path and the process), never unlinked; a stale socket file (nobody listening) is
// replaced; a file that is not a socket is left alone; two servers can never both hold a path.
#include "gazed/daemon/control_server.hpp"

#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

namespace gazed::daemon {
namespace {

namespace asio = boost::asio;
namespace fs = std::filesystem;
using local = asio::local::stream_protocol;
using nlohmann::json;

class SocketOwnership : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gazed-own-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "gazed.sock").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::unique_ptr<ControlServer> server(const std::string& tag) {
    ControlServer::Settings s;
    s.path = path_;
    return std::make_unique<ControlServer>(
        io_, s,
        [tag](const json&) {
          return json{{"ok", true}, {"server", tag}};
        },
        [] { return json::object(); });
  }
  /// One request to whoever serves path_, answered on io_ (polled here).
  std::string ask() {
    local::socket s(io_);
    s.connect(local::endpoint(path_));
    asio::write(s, asio::buffer(std::string("{\"cmd\":\"who\"}\n")));
    std::string reply;
    asio::async_read_until(s, asio::dynamic_buffer(reply), '\n', [](auto, auto) {});
    io_.restart();
    for (int i = 0; i < 200 && reply.find('\n') == std::string::npos; ++i)
      io_.run_for(std::chrono::milliseconds(10));
    return json::parse(reply, nullptr, false).value("server", std::string("?"));
  }

  fs::path dir_;
  std::string path_;
  asio::io_context io_;
};

TEST_F(SocketOwnership, ASecondServerOnALiveSocketIsRefusedAndTheFirstKeepsServing) {
  auto first = server("first");
  ASSERT_FALSE(first->start()) << first->error();
  EXPECT_FALSE(first->replaced_stale());
  EXPECT_EQ(ask(), "first");

  auto second = server("second");
  const std::error_code ec = second->start();
  EXPECT_EQ(ec.value(), EADDRINUSE) << second->error();
  // The error names the path and the process serving it (this test process here).
  EXPECT_NE(second->error().find(path_), std::string::npos) << second->error();
  EXPECT_NE(second->error().find("pid " + std::to_string(::getpid())), std::string::npos)
      << second->error();
  EXPECT_NE(second->error().find("not taken over"), std::string::npos) << second->error();
  second.reset();  // its destructor must not remove the first one's socket either
  EXPECT_TRUE(fs::is_socket(path_));
  EXPECT_EQ(ask(), "first") << "the first server still answers on its path";
}

TEST_F(SocketOwnership, TheLockRefusesASecondServerEvenWhenTheSocketFileWasDeleted) {
  auto first = server("first");
  ASSERT_FALSE(first->start()) << first->error();
  fs::remove(path_);  // someone removed the file: the first server still holds PATH.lock
  auto second = server("second");
  EXPECT_EQ(second->start().value(), EADDRINUSE);
  EXPECT_NE(second->error().find(path_ + ".lock"), std::string::npos) << second->error();
  EXPECT_FALSE(fs::exists(path_)) << "the refused server bound nothing";
}

TEST_F(SocketOwnership, AStaleSocketFileWithNobodyListeningIsReplaced) {
  {  // A socket bound and closed without unlink: what a killed gazed leaves behind.
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strcpy(addr.sun_path, path_.c_str());
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ::close(fd);
  }
  ASSERT_TRUE(fs::is_socket(path_));
  auto s = server("new");
  ASSERT_FALSE(s->start()) << s->error();
  EXPECT_TRUE(s->replaced_stale());
  EXPECT_EQ(ask(), "new");
}

TEST_F(SocketOwnership, AServerStoppedReleasesThePathForTheNextOne) {
  auto first = server("first");
  ASSERT_FALSE(first->start());
  first->stop();
  EXPECT_FALSE(fs::exists(path_)) << "stop() removes its socket";
  auto second = server("second");
  ASSERT_FALSE(second->start()) << second->error();
  EXPECT_FALSE(second->replaced_stale());
  EXPECT_EQ(ask(), "second");
}

TEST_F(SocketOwnership, AFileThatIsNotASocketIsNeverReplaced) {
  std::ofstream(path_) << "operator's notes\n";
  auto s = server("new");
  EXPECT_EQ(s->start().value(), EEXIST);
  EXPECT_NE(s->error().find("is not a socket"), std::string::npos) << s->error();
  std::ifstream in(path_);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "operator's notes");
}

TEST_F(SocketOwnership, APathTooLongForAUnixSocketIsRefusedWithItsLimit) {
  path_ = (dir_ / std::string(120, 'x')).string();
  auto s = server("new");
  EXPECT_EQ(s->start().value(), ENAMETOOLONG);
  EXPECT_NE(s->error().find("1 to 107 bytes"), std::string::npos) << s->error();
}

}  // namespace
}  // namespace gazed::daemon
