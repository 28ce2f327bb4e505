// The command-line reader of the programs (apps/cli/): its grammar, its messages and the
// help layout, on a table of its own.
#include "cli/command_line.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli/number_option.hpp"

namespace gcm::cli {
namespace {

const CommandLine kTool{.program = "tool",
                        .synopsis = "usage: tool [--out DIR] [--fast]\n",
                        .options = {{"--out", "DIR", "output directory"},
                                    {"--fast", "", "cut corners,\nbut not too many"},
                                    {"--hidden", "X", ""}},
                        .epilogue = "Exit status: 0.\n",
                        .help_column = 12,
                        .most_positionals = 1};

Arguments read(const std::vector<const char*>& arguments) {
  std::vector<const char*> argv{"tool"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return read_arguments(kTool, static_cast<int>(argv.size()), argv.data());
}

std::string message(const std::vector<const char*>& arguments) {
  try {
    read(arguments);
  } catch (const UsageError& error) {
    return error.what();
  }
  return "no error";
}

TEST(CommandLine, ReadsOptionsSwitchesAndPositionals) {
  const Arguments given = read({"--out", "dir", "run", "--fast"});
  EXPECT_EQ(given.value("--out"), "dir");
  EXPECT_TRUE(given.has("--fast"));
  EXPECT_FALSE(given.has("--hidden"));
  EXPECT_EQ(given.value("--hidden"), std::nullopt);
  EXPECT_EQ(given.positionals(), std::vector<std::string>{"run"});
}

TEST(CommandLine, UnknownOptionIsNamed) {
  EXPECT_EQ(message({"--frobnicate"}), "unknown argument '--frobnicate'");
  EXPECT_EQ(message({"-x"}), "unknown argument '-x'");
}

TEST(CommandLine, MissingValueIsNamed) {
  EXPECT_EQ(message({"run", "--out"}), "--out needs a value");
}

TEST(CommandLine, ValueIsTheNextArgumentWhateverItLooksLike) {
  EXPECT_EQ(read({"--out", "--fast"}).value("--out"), "--fast");
  EXPECT_EQ(read({"--hidden", "-1"}).value("--hidden"), "-1");
}

TEST(CommandLine, RepeatedOptionKeepsEveryValueAndTheLastCounts) {
  const Arguments given = read({"--out", "a", "--fast", "--out", "b"});
  EXPECT_EQ(given.value("--out"), "b");
  EXPECT_EQ(given.values("--out"), (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(given.given().size(), 3u);
  EXPECT_EQ(given.given()[1].first, "--fast");
}

TEST(CommandLine, EqualsFormIsNotRead) {
  EXPECT_EQ(message({"--out=dir"}), "unknown argument '--out=dir'");
}

TEST(CommandLine, PositionalsBeyondTheMostAreRefused) {
  EXPECT_EQ(message({"one", "two"}), "unknown argument 'two'");
}

TEST(CommandLine, HelpAndVersionEndTheReading) {
  EXPECT_TRUE(read({"--help", "--frobnicate"}).has("--help"));
  EXPECT_TRUE(read({"-h"}).has("--help"));
  const Arguments version = read({"--out", "dir", "--version", "--out"});
  EXPECT_TRUE(version.has("--version"));
  EXPECT_EQ(version.value("--out"), "dir");
  EXPECT_EQ(message({"--frobnicate", "--help"}), "unknown argument '--frobnicate'");
}

TEST(CommandLine, HelpListsTheDescribedOptionsAtTheColumn) {
  EXPECT_EQ(help_text(kTool),
            "usage: tool [--out DIR] [--fast]\n"
            "\n"
            "  --out DIR output directory\n"
            "  --fast    cut corners,\n"
            "            but not too many\n"
            "  --help    this text\n"
            "  --version version and build\n"
            "\n"
            "Exit status: 0.\n");
}

TEST(NumberOption, TheWholeTextMustBeANumberInRange) {
  EXPECT_EQ(parse_number("--n", "12", 1, 100, "1 to 100"), 12);
  EXPECT_DOUBLE_EQ(parse_number("--x", "2.5", 0.0, 3.0, "0 to 3"), 2.5);
  for (const char* bad : {"", "2x", "abc", "0", "101", "99999999999999"}) {
    try {
      parse_number("--n", bad, 1, 100, "1 to 100");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const UsageError& error) {
      EXPECT_EQ(std::string(error.what()),
                std::string("--n: expected 1 to 100, got '") + bad + "'");
    }
  }
  EXPECT_THROW(parse_number("--x", "nan", 0.0, 3.0, "0 to 3"), UsageError);
  EXPECT_THROW(parse_number("--x", "", 0.0, 3.0, "0 to 3"), UsageError);
}

}  // namespace
}  // namespace gcm::cli
