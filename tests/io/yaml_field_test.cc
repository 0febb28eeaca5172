// The YAML field reader: values come back validated, and every error names the file, the line
// and the field.

#include "rtcal/io/yaml_field.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/io/text_table.h"
#include "rtcal/io/yaml_writer.h"

namespace rtcal::io {
namespace {

using ::testing::HasSubstr;

const char* kDocument = R"(name: dish
count: 12
big: 9007199254740993
flag: true
sigma: {value: 0.5, unit: mm}
unit: ft
hand: left
kind: rim
xyz: [1.5, -2, 3e2]
ids: [a, b, c]
nested:
  inner: 4
)";

// The InputError `read` throws.
template <typename Read>
InputError ErrorOf(Read read) {
  try {
    read();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", {});
}

TEST(YamlField, ReadsValidatedValues) {
  const Field root = Field::Parse(kDocument, "doc.yaml");
  EXPECT_EQ(root["name"].String(), "dish");
  EXPECT_EQ(root["count"].Int(), 12);
  EXPECT_EQ(root["big"].Int64(), 9007199254740993);
  EXPECT_EQ(root["big"].UInt64(), 9007199254740993u);
  EXPECT_TRUE(root["flag"].Bool());
  EXPECT_DOUBLE_EQ(root["sigma"].Length(), 0.0005);
  EXPECT_EQ(root["unit"].Unit(), LengthUnit::kFeet);
  EXPECT_EQ(root["hand"].Handedness(), Handedness::kLeft);
  EXPECT_EQ(root["kind"].Choice({"given", "rim"}), "rim");
  EXPECT_EQ(root["kind"].Choice<int>({{"given", 1}, {"rim", 2}}), 2);
  EXPECT_EQ(root["xyz"].Vector3(), Eigen::Vector3d(1.5, -2, 300));
  EXPECT_EQ(root["ids"].Strings(), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(root["nested"]["inner"].Positive(), 4.0);
  EXPECT_EQ(root["xyz"][1].name(), "xyz[1]");
  EXPECT_EQ(root["nested"]["inner"].line(), 12);
}

TEST(YamlField, OptionalFieldsFallBack) {
  const Field root = Field::Parse(kDocument, "doc.yaml");
  EXPECT_EQ(root.NumberOr("count", 1.0), 12.0);
  EXPECT_EQ(root.NumberOr("absent", 1.5), 1.5);
  EXPECT_EQ(root.PositiveOr("absent", 2.5), 2.5);
  EXPECT_EQ(root.StringOr("absent", "x"), "x");
  EXPECT_EQ(root.BoolOr("flag", false), true);
  EXPECT_FALSE(root.Has("absent"));
  EXPECT_TRUE(root["nested"].Has("inner"));
}

TEST(YamlField, UnknownKeyNamesItsLineAndTheKnownOnes) {
  const Field root = Field::Parse("a: 1\nb: 2\nc: 3\n", "doc.yaml");
  const InputError e = ErrorOf([&] { root.OnlyKeys({"a", "b"}); });
  EXPECT_EQ(e.location().file, "doc.yaml");
  EXPECT_EQ(e.location().line, 3);
  EXPECT_EQ(e.location().field, "c");
  EXPECT_THAT(e.what(), HasSubstr("c is not a known field here (known: a, b)"));
}

TEST(YamlField, SchemaVersionIsTheOneThisRtcalReads) {
  const Field root = Field::Parse("name: a\nrtcal_thing: 2\n", "doc.yaml");
  EXPECT_NO_THROW(root.RequireSchemaVersion("rtcal_thing", 2));
  const InputError e = ErrorOf([&] { root.RequireSchemaVersion("rtcal_thing", 1); });
  EXPECT_EQ(e.location().line, 2);
  EXPECT_EQ(e.location().field, "rtcal_thing");
  EXPECT_THAT(e.what(), HasSubstr("rtcal_thing must be 1 (the schema this rtcal reads), got 2"));
  const Field text = Field::Parse("rtcal_thing: one\n", "doc.yaml");
  EXPECT_THAT(ErrorOf([&] { text.RequireSchemaVersion("rtcal_thing", 1); }).what(),
              HasSubstr("the schema version 1"));
  EXPECT_THAT(ErrorOf([&] { root.RequireSchemaVersion("rtcal_other", 1); }).what(),
              HasSubstr("rtcal_other"));
}

TEST(YamlField, DuplicateKeyIsAnError) {
  const Field root = Field::Parse("points:\n  a: 1\n  a: 2\n", "doc.yaml");
  const InputError e = ErrorOf([&] { root["points"].OnlyKeys({"a"}); });
  EXPECT_EQ(e.location().line, 3);
  EXPECT_EQ(e.location().field, "points.a");
  EXPECT_THAT(e.what(), HasSubstr("points.a is given twice"));
}

TEST(YamlField, WrongTypeNamesWhatWasFound) {
  const Field root = Field::Parse(kDocument, "doc.yaml");
  InputError e = ErrorOf([&] { root["name"].Number(); });
  EXPECT_EQ(e.location().line, 1);
  EXPECT_EQ(e.location().field, "name");
  EXPECT_THAT(e.what(), HasSubstr("name must be a number, got 'dish'"));
  e = ErrorOf([&] { root["xyz"].String(); });
  EXPECT_THAT(e.what(), HasSubstr("xyz must be a string, got '(a list)'"));
  e = ErrorOf([&] { root["name"].Bool(); });
  EXPECT_THAT(e.what(), HasSubstr("must be true or false"));
  e = ErrorOf([&] { root["xyz"][0].Int(); });
  EXPECT_EQ(e.location().field, "xyz[0]");
  EXPECT_THAT(e.what(), HasSubstr("must be a whole number, got '1.5'"));
  e = ErrorOf([&] { root["ids"].Vector3(); });
  EXPECT_THAT(e.what(), HasSubstr("must be a number, got 'a'"));
  e = ErrorOf([&] { root["xyz"].Vector2(); });
  EXPECT_THAT(e.what(), HasSubstr("xyz must be a list of 2 numbers"));
  e = ErrorOf([&] { root["kind"].Choice({"given", "none"}); });
  EXPECT_THAT(e.what(), HasSubstr("kind must be one of given, none, got 'rim'"));
  e = ErrorOf([&] { root["hand"].Unit(); });
  EXPECT_THAT(e.what(), HasSubstr("hand must be one of m, mm, um, ft, in, got 'left'"));
  e = ErrorOf([&] { root["xyz"][1].Positive(); });
  EXPECT_THAT(e.what(), HasSubstr("must be > 0, got -2"));
}

TEST(YamlField, NumbersAreDecimalAndFinite) {
  for (const char* bad : {"0x10", "1.5abc", "1,5", "'  2'", "1e999"}) {
    const Field root = Field::Parse(std::string("x: ") + bad + "\n", "doc.yaml");
    EXPECT_THROW(root["x"].Number(), InputError) << bad;
  }
  for (const char* infinite : {".inf", "-.inf", ".NaN", "inf", "nan"}) {
    const Field root = Field::Parse(std::string("x: ") + infinite + "\n", "doc.yaml");
    EXPECT_THAT(ErrorOf([&] { root["x"].Number(); }).what(), HasSubstr("x must be finite"))
        << infinite;
  }
  const Field root = Field::Parse("a: +1.25\nb: 010\nc: -3\n", "doc.yaml");
  EXPECT_EQ(root["a"].Number(), 1.25);
  EXPECT_EQ(root["b"].Int(), 10);  // decimal, not octal
  EXPECT_THROW(root["c"].UInt64(), InputError);
}

TEST(YamlField, MissingFieldNamesTheFieldAtItsMapping) {
  const Field root = Field::Parse(kDocument, "doc.yaml");
  InputError e = ErrorOf([&] { root["nested"]["outer"]; });
  EXPECT_EQ(e.location().line, 12);
  EXPECT_EQ(e.location().field, "nested.outer");
  EXPECT_THAT(e.what(), HasSubstr("nested is missing the required field 'outer'"));
  e = ErrorOf([&] { root["design"]; });
  EXPECT_EQ(e.location().field, "design");
  EXPECT_THAT(e.what(), HasSubstr("the document is missing the required field 'design'"));
  e = ErrorOf([&] { root["ids"][3]; });
  EXPECT_THAT(e.what(), HasSubstr("ids has 3 elements, element 4 is missing"));
}

TEST(YamlField, BadUnitNamesTheUnitField) {
  const Field root = Field::Parse("tag_size:\n  value: 3\n  unit: cm\n", "doc.yaml");
  const InputError e = ErrorOf([&] { root["tag_size"].Length(); });
  EXPECT_EQ(e.location().line, 3);
  EXPECT_EQ(e.location().field, "tag_size.unit");
  EXPECT_THAT(e.what(), HasSubstr("tag_size.unit must be one of m, mm, um, ft, in, got 'cm'"));
  const Field extra = Field::Parse("l: {value: 3, unit: m, note: x}\n", "doc.yaml");
  EXPECT_THAT(ErrorOf([&] { extra["l"].Length(); }).what(), HasSubstr("l.note is not a known"));
}

TEST(YamlField, SyntaxErrorsAndMissingFilesAreLocated) {
  InputError e = ErrorOf([] { Field::Parse("a: [1, 2\nb: 3\n", "doc.yaml"); });
  EXPECT_EQ(e.location().file, "doc.yaml");
  EXPECT_GT(e.location().line, 0);
  EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
  e = ErrorOf([] { Field::LoadFile("/nonexistent/x.yaml", "scenario file"); });
  EXPECT_EQ(e.location().file, "/nonexistent/x.yaml");
  EXPECT_THAT(e.what(), HasSubstr("cannot open the scenario file"));
  // A directory (found by the fuzzer as a camera path: it escaped as std::ios_base::failure) and
  // a device are refused before any read, by the YAML and the table readers alike.
  const std::string directory = ::testing::TempDir();
  e = ErrorOf([&] { Field::LoadFile(directory, "camera file"); });
  EXPECT_EQ(e.location().file, directory);
  EXPECT_THAT(e.what(), HasSubstr("the camera file is a directory, not a file"));
  e = ErrorOf([] { Field::LoadFile("/dev/zero", "project file"); });
  EXPECT_THAT(e.what(), HasSubstr("the project file is a special file, not a file"));
  e = ErrorOf([&] { ReadTextTable(directory, "measurement file"); });
  EXPECT_THAT(e.what(), HasSubstr("the measurement file is a directory, not a file"));
}

TEST(YamlField, AStringWithANulByteIsRefusedWhole) {
  // A quoted "\0" would cut every message quoting the value at the NUL.
  const Field root = Field::Parse("name: \"abc\\0def\"\n", "doc.yaml");
  const InputError e = ErrorOf([&] { root["name"].String(); });
  EXPECT_EQ(e.location().field, "name");
  EXPECT_THAT(e.what(), HasSubstr("name holds a NUL byte"));
}

TEST(YamlField, ParsedTurnsAnArgumentErrorIntoAnInputError) {
  const Field root = Field::Parse("hand: up\n", "doc.yaml");
  const InputError e = ErrorOf([&] { root["hand"].Parsed(ParseHandedness); });
  EXPECT_EQ(e.location().field, "hand");
  EXPECT_THAT(e.what(), HasSubstr("hand must be 'right' or 'left', got 'up'"));
}

TEST(YamlWriter, WritesWhatTheReaderReadsBack) {
  YamlWriter out;
  out.BeginMap();
  out.Key("name").Value("a: colon");
  out.Key("tenth").Value(0.1);
  out.Key("third").Value(1.0 / 3.0);
  out.Key("count").Value(3);
  out.Key("big").Value(std::int64_t{1} << 40);
  out.Key("flag").Value(false);
  out.Key("sigma").Length(0.0005, LengthUnit::kMillimetres);
  out.Key("ids").Strings({"a", "b"});
  out.Key("list").BeginList().Value(1.5).Value(-2.0).EndList();
  out.EndMap();
  const std::string text = out.str();
  EXPECT_THAT(text, HasSubstr("tenth: 0.1\n"));
  EXPECT_THAT(text, HasSubstr("sigma: {value: 0.5, unit: mm}"));
  EXPECT_THAT(text, HasSubstr("ids: [a, b]"));
  const Field root = Field::Parse(text, "written");
  EXPECT_EQ(root["name"].String(), "a: colon");
  EXPECT_EQ(root["tenth"].Number(), 0.1);
  EXPECT_EQ(root["third"].Number(), 1.0 / 3.0);
  EXPECT_EQ(root["count"].Int(), 3);
  EXPECT_EQ(root["big"].Int64(), std::int64_t{1} << 40);
  EXPECT_FALSE(root["flag"].Bool());
  EXPECT_DOUBLE_EQ(root["sigma"].Length(), 0.0005);
  EXPECT_EQ(root["ids"].Strings(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(root["list"].Numbers(), (std::vector<double>{1.5, -2.0}));
}

TEST(YamlWriter, AnUnfinishedDocumentIsAnInternalError) {
  YamlWriter out;
  out.BeginMap().Key("a").EndList();
  EXPECT_THROW(out.str(), InternalError);
}

}  // namespace
}  // namespace rtcal::io
