// --log and --summary made ready before the run (issue 9 item 3): the same
// file named twice is refused before either is touched, an unwritable path
// fails at start, a refused start leaves no summary file, and the summary is
// written whole or not at all (every write, the sync, the close and the
// rename checked; SIGXFSZ/SIGPIPE at their default dispositions survived).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "daemon/output_files.hpp"

namespace cmracd::daemon {
namespace {

bool exists(const std::string& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0;
}

std::string read(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write(const std::string& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") names.push_back(n);
    }
    ::closedir(d);
  }
  return names;
}

// A fresh empty directory per test, removed with what is left in it.
class OutputFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = ::testing::TempDir() + "cmracd_outputs_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    for (const auto& n : entries(dir_)) std::remove((dir_ + "/" + n).c_str());
    ::rmdir(dir_.c_str());
  }
  std::string at(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

template <typename Error>
std::string message_of(const std::string& log, const std::string& summary) {
  try {
    (void)open_output_files(log, summary);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_F(OutputFilesTest, TheSamePathForLogAndSummaryIsRefusedBeforeAnythingIsTouched) {
  // Not there yet, spelt two ways: refused, and nothing created.
  std::string m = message_of<OutputConflictError>(at("run.csv"), dir_ + "/./run.csv");
  EXPECT_NE(m.find("same file"), std::string::npos) << m;
  EXPECT_NE(m.find(at("run.csv")), std::string::npos) << m;
  EXPECT_TRUE(entries(dir_).empty());
  // There already: its content is not truncated by the refused start.
  write(at("run.csv"), "precious\n");
  m = message_of<OutputConflictError>(at("run.csv"), at("run.csv"));
  EXPECT_NE(m.find("same file"), std::string::npos) << m;
  EXPECT_EQ(read(at("run.csv")), "precious\n");
  // A hard link and a symlink to it are the same file too.
  ASSERT_EQ(::link(at("run.csv").c_str(), at("hard.json").c_str()), 0);
  ASSERT_EQ(::symlink("run.csv", at("soft.json").c_str()), 0);
  EXPECT_NE(message_of<OutputConflictError>(at("run.csv"), at("hard.json")), "(no error)");
  EXPECT_NE(message_of<OutputConflictError>(at("soft.json"), at("run.csv")), "(no error)");
  // A dangling symlink names the file it would create.
  ASSERT_EQ(::symlink("later.csv", at("dangling.json").c_str()), 0);
  EXPECT_NE(message_of<OutputConflictError>(at("later.csv"), at("dangling.json")), "(no error)");
  EXPECT_FALSE(exists(at("later.csv")));
  EXPECT_EQ(read(at("run.csv")), "precious\n");
  // /dev/stdout twice.
  EXPECT_NE(message_of<OutputConflictError>("/dev/stdout", "/dev/stdout"), "(no error)");
  // An argument error, distinct from "cannot write": main maps it to exit 2.
  EXPECT_THROW(check_distinct_outputs(at("a.csv"), dir_ + "//a.csv"), OutputConflictError);
  EXPECT_NO_THROW(check_distinct_outputs(at("a.csv"), at("a.json")));
  EXPECT_NO_THROW(check_distinct_outputs("", at("a.json")));
}

TEST_F(OutputFilesTest, AnUnwritableSummaryFailsAtStartAndLeavesTheLogUntouched) {
  write(at("run.csv"), "old log\n");
  write(at("plain"), "x");
  for (const std::string& bad : {at("missing-dir/s.json"), at("plain/s.json"), dir_}) {
    const std::string m = message_of<OutputFileError>(at("run.csv"), bad);
    EXPECT_NE(m.find("cannot write the summary to '" + bad + "'"), std::string::npos) << m;
    EXPECT_EQ(read(at("run.csv")), "old log\n") << "the log was opened before the summary was refused";
  }
  if (::geteuid() != 0) {  // root writes anywhere: this one needs an ordinary user
    ::mkdir(at("ro").c_str(), 0500);
    const std::string m = message_of<OutputFileError>(at("run.csv"), at("ro/s.json"));
    EXPECT_NE(m.find(std::strerror(EACCES)), std::string::npos) << m;
    ::rmdir(at("ro").c_str());
  }
  std::remove(at("plain").c_str());
}

TEST_F(OutputFilesTest, AnUnwritableLogFailsAtStartAndLeavesNoSummaryFile) {
  const std::string m = message_of<OutputFileError>(at("missing-dir/run.csv"), at("s.json"));
  EXPECT_NE(m.find("cannot open log file '" + at("missing-dir/run.csv") + "'"), std::string::npos) << m;
  EXPECT_TRUE(entries(dir_).empty()) << "the summary's temporary file was left behind";
  // A directory as the log.
  EXPECT_NE(message_of<OutputFileError>(dir_, at("s.json")).find(std::strerror(EISDIR)), std::string::npos);
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(OutputFilesTest, AFifoWithoutAReaderIsRefusedAtOnceNotWaitedFor) {
  ASSERT_EQ(::mkfifo(at("fifo").c_str(), 0600), 0);
  const std::string m = message_of<OutputFileError>(at("fifo"), "");
  EXPECT_NE(m.find("no process has open for reading"), std::string::npos) << m;
}

TEST_F(OutputFilesTest, ARunThatEndsBeforeTheSummaryLeavesNoSummaryFile) {
  // A configuration or activation error after the outputs were opened: the
  // summary path holds nothing new (no file, or its old content).
  {
    auto files = open_output_files(at("run.csv"), at("s.json"));
    EXPECT_TRUE(files.log.is_open());
    EXPECT_TRUE(files.summary.is_open());
  }
  EXPECT_FALSE(exists(at("s.json")));
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"run.csv"});
  write(at("old.json"), "{\"old\": 1}\n");
  { auto files = open_output_files("", at("old.json")); }
  EXPECT_EQ(read(at("old.json")), "{\"old\": 1}\n");
}

TEST_F(OutputFilesTest, TheSummaryIsWrittenWholeAndReplacesTheOldOne) {
  write(at("s.json"), "{\"old\": 1}\n");
  ::chmod(at("s.json").c_str(), 0640);
  auto files = open_output_files("", at("s.json"));
  EXPECT_FALSE(files.log.is_open());
  EXPECT_EQ(read(at("s.json")), "{\"old\": 1}\n");  // untouched until the end
  EXPECT_EQ(files.summary.commit("{\"new\": 2}\n"), "");
  EXPECT_EQ(read(at("s.json")), "{\"new\": 2}\n");
  struct stat st {};
  ASSERT_EQ(::stat(at("s.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);  // the replaced file's permissions
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"s.json"});
  // Once only.
  EXPECT_NE(files.summary.commit("again"), "");
  EXPECT_EQ(read(at("s.json")), "{\"new\": 2}\n");
  // Through a symlink: the link stays, its target gets the summary.
  ASSERT_EQ(::symlink("s.json", at("link.json").c_str()), 0);
  auto via_link = open_summary_output(at("link.json"));
  EXPECT_EQ(via_link.commit("{\"linked\": 3}\n"), "");
  EXPECT_EQ(read(at("s.json")), "{\"linked\": 3}\n");
  struct stat ls {};
  ASSERT_EQ(::lstat(at("link.json").c_str(), &ls), 0);
  EXPECT_TRUE(S_ISLNK(ls.st_mode));
}

TEST_F(OutputFilesTest, AFailingSummaryWriteIsAMessageNotSilence) {
  // A stream target is opened at start and written at the end.
  auto null = open_summary_output("/dev/null");
  EXPECT_EQ(null.commit("{}\n"), "");
  auto full = open_summary_output("/dev/full");
  const std::string m = full.commit("{}\n");
  EXPECT_NE(m.find("writing the summary to '/dev/full': "), std::string::npos) << m;
  EXPECT_NE(m.find(std::strerror(ENOSPC)), std::string::npos) << m;
}

void summary_past_the_file_size_limit(const std::string& path) {
  // SIGXFSZ at its default (fatal) disposition; 1000 bytes allowed, 5000
  // written: commit() returns EFBIG, the old summary stays, no temp file.
  std::ofstream(path) << "{\"old\": 1}\n";
  rlimit lim{1000, 1000};
  if (setrlimit(RLIMIT_FSIZE, &lim) != 0) std::_Exit(2);
  auto s = open_summary_output(path);
  const std::string m = s.commit(std::string(5000, ' '));
  if (m.find(std::strerror(EFBIG)) == std::string::npos) {
    std::fprintf(stderr, "commit said: '%s'\n", m.c_str());
    std::_Exit(3);
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  if (line != "{\"old\": 1}") std::_Exit(4);
  std::_Exit(0);
}

TEST_F(OutputFilesTest, TheFileSizeLimitIsAReportedSummaryErrorNotSIGXFSZ) {
  EXPECT_EXIT(summary_past_the_file_size_limit(at("s.json")), ::testing::ExitedWithCode(0), "");
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"s.json"});
}

void summary_to_a_closed_pipe() {
  int p[2];
  if (::pipe(p) != 0) std::_Exit(2);
  const std::string path = "/proc/self/fd/" + std::to_string(p[1]);
  auto s = open_summary_output(path);
  ::close(p[0]);
  const std::string m = s.commit("{}\n");
  if (m.find(std::strerror(EPIPE)) == std::string::npos) {
    std::fprintf(stderr, "commit said: '%s'\n", m.c_str());
    std::_Exit(3);
  }
  std::_Exit(0);
}

TEST_F(OutputFilesTest, AClosedPipeIsAReportedSummaryErrorNotSIGPIPE) {
  EXPECT_EXIT(summary_to_a_closed_pipe(), ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace cmracd::daemon
