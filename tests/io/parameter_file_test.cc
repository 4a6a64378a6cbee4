#include "app/all_parameters.h"
#include "approx.h"
#include "io/input_error.h"
#include "io/parameter_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace
{
  std::string write_prm(const std::string &name, const std::string &text)
  {
    const std::string path = musculus::testing::temporary_path(name);
    std::ofstream(path) << text;
    return path;
  }

  std::string error_of(const std::string &file, const std::vector<std::string> &overrides = {})
  {
    try
      {
        musculus::AllParameters::read(file, overrides);
      }
    catch (const musculus::InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(ParameterFile, DefaultsWithoutFile)
{
  const auto p = musculus::AllParameters::read("", {});
  EXPECT_EQ(p.general.random_seed, 1u);
}

TEST(ParameterFile, FileAndOverrideAreApplied)
{
  const auto path = write_prm("ok.prm", "subsection General\n  set Random seed = 7\nend\n");
  EXPECT_EQ(musculus::AllParameters::read(path, {}).general.random_seed, 7u);
  EXPECT_EQ(musculus::AllParameters::read(path, {"General/Random seed=9"}).general.random_seed, 9u);
}

TEST(ParameterFile, WrongValueNamesFileLineEntryAndPattern)
{
  const auto path =
    write_prm("bad_value.prm", "\nsubsection General\n  set Random seed = -3\nend\n");
  const auto m = error_of(path);
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("3"), std::string::npos) << m; // line 3
  EXPECT_NE(m.find("Random seed"), std::string::npos) << m;
  EXPECT_NE(m.find("Integer"), std::string::npos) << m; // the expected pattern
}

TEST(ParameterFile, UnknownEntryAndMissingFileAreRejected)
{
  const auto path = write_prm("unknown.prm", "subsection General\n  set Random sed = 3\nend\n");
  EXPECT_NE(error_of(path).find("Random sed"), std::string::npos) << error_of(path);
  EXPECT_NE(error_of("/nonexistent/x.prm").find("/nonexistent/x.prm"), std::string::npos);
}

TEST(ParameterFile, BadOverridesAreRejected)
{
  EXPECT_NE(error_of("", {"General/Random seed"}).find("Subsection/Entry=value"),
            std::string::npos);
  EXPECT_NE(error_of("", {"General/Nonsense=1"}).find("Nonsense"), std::string::npos);
  EXPECT_NE(error_of("", {"General/Random seed=x"}).find("Random seed"), std::string::npos);
}

// scenarios/default.prm is what `musculus print-parameters` prints (STYLE.md): every entry at its
// default with its documentation. When a default or a doc string changes, regenerate it with
//   build/musculus print-parameters > scenarios/default.prm
TEST(ParameterFile, CommittedDefaultFileIsCurrent)
{
  dealii::ParameterHandler prm;
  musculus::AllParameters::declare_parameters(prm);
  musculus::io::read_parameters(prm, "", {});
  const std::string printed = musculus::io::documented_parameters(prm);
  const std::string path    = std::string(MUSCULUS_SOURCE_DIR) + "/scenarios/default.prm";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path << " is missing";
  const std::string committed((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
  EXPECT_EQ(committed, printed) << path
                                << " differs from print-parameters: regenerate it with "
                                   "build/musculus print-parameters > scenarios/default.prm";

  // Reading the committed file back gives the defaults again (the printed file is valid input).
  dealii::ParameterHandler again;
  musculus::AllParameters::declare_parameters(again);
  musculus::io::read_parameters(again, path, {});
  EXPECT_EQ(musculus::io::documented_parameters(again), printed);
}
