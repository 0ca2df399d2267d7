// read_sumocfg (bridge/sumocfg.h) reads a SUMO configuration as SUMO does. Each case below is a
// file `sumo -c` runs (checked by hand with SUMO 1.15) that the first reader, a regular
// expression per option, read wrongly: a commented-out option won (a run at the commented
// step-length of 0.5 s for the commented 5 s), single quotes, SUMO's synonyms, a space inside a
// file name and clock times were refused; a 20 s step-length went to SUMO, which aborted on an
// assertion with a half-written output folder left behind; mesosim ran with every AV at
// position 0 and lane -1073741824; begin == end ran until the network was empty.
#include "bridge/sumocfg.h"
#include "bridge/sumo_file.h"
#include "common/error.h"
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace l2d {
namespace {

namespace fs = std::filesystem;
using test::fresh_dir;
using test::write_text;

/// A folder with a network, two route files (one with a space and a non-ASCII letter in its name)
/// and an additional file; the .sumocfg text is the test's.
class SumoConfigReader : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fresh_dir("sumocfg-reader");
        for (const char* f : {"net.net.xml", "a.rou.xml", "my routes ü.rou.xml", "extra.add.xml"}) write_text(dir_ / f, "<x/>");
    }
    SumoConfig read(const std::string& text) {
        write_text(dir_ / "run.sumocfg", text);
        return read_sumocfg((dir_ / "run.sumocfg").string());
    }
    std::string refusal(const std::string& text) {
        try {
            read(text);
        } catch (const InputError& e) {
            return e.what();
        }
        return "(accepted)";
    }
    std::string in(const char* f) const { return (dir_ / f).lexically_normal().string(); }
    fs::path dir_;
};

TEST_F(SumoConfigReader, ReadsTheOptionsAsSumoDoes) {
    const SumoConfig c = read(R"(<?xml version="1.0"?>
<!-- <end value="5"/> <step-length value="0.5"/> <net-file value="missing.net.xml"/> -->
<configuration>
  <input>
    <net-file value='net.net.xml'/>
    <route-files value="a.rou.xml, my routes ü.rou.xml"/>
    <additional-files value="extra.add.xml"/>
  </input>
  <time><begin value="0:01:00"/><end value="1:00:00:00"/><step-length value="0.1"/></time>
  <random_number><seed value="7"/></random_number>
  <output><tripinfo-output value="trips.xml"/><fcd-output value=""/></output>
</configuration>)");
    EXPECT_EQ(c.net_file, in("net.net.xml"));
    ASSERT_EQ(c.route_files.size(), 2u);
    EXPECT_EQ(c.route_files[1], in("my routes ü.rou.xml"));
    ASSERT_EQ(c.additional_files.size(), 1u);
    EXPECT_EQ(c.begin_s.value_or(-1), 60.0);
    EXPECT_EQ(c.end_s.value_or(-1), 86400.0);
    EXPECT_EQ(c.step_length_s.value_or(-1), 0.1);
    EXPECT_EQ(c.seed.value_or(0), 7u);
    ASSERT_EQ(c.outputs.size(), 1u);  // fcd-output "" writes nothing
    EXPECT_EQ(c.outputs[0], "tripinfo-output");
}

TEST_F(SumoConfigReader, TakesSumosSynonymsAndTheLaterOfTwoElements) {
    const SumoConfig c = read(R"(<sumoConfiguration><n value="missing.net.xml"/><net value="net.net.xml"/>
        <r value="a.rou.xml"/><a value="extra.add.xml"/><b value="10"/><e value="-1"/></sumoConfiguration>)");
    EXPECT_EQ(c.net_file, in("net.net.xml"));
    EXPECT_EQ(c.route_files.size(), 1u);
    EXPECT_EQ(c.additional_files.size(), 1u);
    EXPECT_EQ(c.begin_s.value_or(-1), 10.0);
    EXPECT_FALSE(c.end_s.has_value()) << "end -1 is SUMO's 'no end'";
}

TEST_F(SumoConfigReader, RefusesWhatSumoCannotRunOrTheBridgeCannotDrive) {
    const std::string net = R"(<input><net-file value="net.net.xml"/></input>)";
    const auto cfg = [&](const std::string& body) { return "<configuration>" + net + body + "</configuration>"; };
    EXPECT_NE(refusal(cfg(R"(<time><step-length value="20"/></time>)")).find("step-length 20 s is outside [0.001, 10] s"),
              std::string::npos);
    EXPECT_NE(refusal(cfg(R"(<time><step-length value="0.0001"/></time>)")).find("outside"), std::string::npos);
    EXPECT_NE(refusal(cfg(R"(<mesoscopic><mesosim value="true"/></mesoscopic>)")).find("mesosim"), std::string::npos);
    EXPECT_EQ(read(cfg(R"(<mesoscopic><mesosim value="false"/></mesoscopic>)")).net_file, in("net.net.xml"));
    // SUMO would write or print something and run nothing: the list --sumo-arg refuses too.
    EXPECT_NE(refusal(cfg(R"(<report><help value="true"/></report>)")).find("help is set: SUMO would print its help"),
              std::string::npos);
    EXPECT_NE(refusal(cfg(R"(<report><print-options value="1"/></report>)")).find("print-options is set: SUMO would print"),
              std::string::npos);
    EXPECT_NE(refusal(cfg(R"(<configuration><save-schema value="s.xsd"/></configuration>)")).find("save-schema is set"),
              std::string::npos);
    EXPECT_EQ(read(cfg(R"(<report><help value="false"/><version value="false"/></report><save-template value=""/>)")).net_file,
              in("net.net.xml"));
    EXPECT_NE(refusal(cfg(R"(<traci_server><remote-port value="9998"/></traci_server>)")).find("remote-port is set: SUMO would wait"),
              std::string::npos);
    EXPECT_EQ(read(cfg(R"(<traci_server><remote-port value="0"/></traci_server>)")).net_file, in("net.net.xml"));
    EXPECT_EQ(refused_sumo_option("C"), refused_sumo_option("save-configuration"));
    EXPECT_EQ(refused_sumo_option("end"), nullptr);
    EXPECT_NE(refusal(cfg(R"(<time><begin value="50"/><end value="50"/></time>)")).find("end 50 s is not after begin 50 s"),
              std::string::npos);
    EXPECT_NE(refusal(cfg(R"(<time><end value="soon"/></time>)")).find("end 'soon' is not a number of seconds"),
              std::string::npos);
    EXPECT_NE(refusal(cfg(R"(<time><end value="1:2"/></time>)")).find("not a number of seconds"), std::string::npos);
    EXPECT_NE(refusal(cfg(R"(<input><route-files value="a.rou.xml,gone.rou.xml"/></input>)")).find("gone.rou.xml"),
              std::string::npos);
    EXPECT_NE(refusal("<configuration><!-- <net-file value=\"net.net.xml\"/> --></configuration>").find("names no net-file"),
              std::string::npos);
    const std::string broken = refusal("<configuration><input><net-file value=\"net.net.xml\"></input></configuration>");
    EXPECT_NE(broken.find("not well-formed XML"), std::string::npos) << broken;
    EXPECT_EQ(broken.rfind("--sumocfg " + (dir_ / "run.sumocfg").string(), 0), 0u) << "names the file first: " << broken;
}

// A vType whose emergencyDecel is below its decel: SUMO 1.15 warns, and Debian's build aborted
// on an assertion in MSCFModel::finalizeSpeed when one of a plain flow of them braked hard (a
// session's check: 1 of 3 seeds, exit 134, no AV involved). declared_vtypes refuses it naming
// the file and vType; decel defaults to SUMO's 4.5 m/s^2 only for a vType naming no vClass.
TEST(DeclaredVTypes, AnEmergencyDecelBelowDecelIsRefusedNamingTheFileAndVType) {
    const fs::path dir = fresh_dir("declared-vtypes");
    const auto problem = [&](const std::string& vtypes) -> std::string {
        write_text(dir / "r.rou.xml", "<routes>\n" + vtypes + "\n</routes>\n");
        try {
            declared_vtypes({(dir / "r.rou.xml").string()}, "av_");
        } catch (const InputError& e) {
            return e.what();
        }
        return "(accepted)";
    };
    const std::string file = (dir / "r.rou.xml").string();
    EXPECT_EQ(problem(R"(<vType id="h" decel="4.5" emergencyDecel="3"/>)"),
              file + ": vType 'h': emergencyDecel 3 m/s^2 is below decel 4.5 m/s^2 (SUMO warns, and aborts on an "
                     "assertion when such a vehicle brakes hard): give emergencyDecel >= decel");
    // Spread over lines, single quotes, blanks around the value; SUMO's default decel.
    EXPECT_NE(problem("<vType id='k'\n  emergencyDecel = ' 2.5 '/>").find("vType 'k': emergencyDecel 2.5 m/s^2 is below decel 4.5"),
              std::string::npos);
    EXPECT_NE(problem(R"(<vType id="a" vClass="truck" decel="4" emergencyDecel="3.9"/>)").find("below decel 4 m/s^2"),
              std::string::npos);
    for (const char* fine : {R"(<vType id="h" decel="4.5" emergencyDecel="4.5"/>)",  // equal: SUMO is silent
                             R"(<vType id="h" decel="12"/>)",                        // SUMO's default: max(9, decel)
                             R"(<vType id="h" emergencyDecel="5"/>)",                // above SUMO's default decel
                             R"(<vType id="b" vClass="bicycle" emergencyDecel="3"/>)",  // its class's decel unknown here
                             R"(<!-- <vType id="h" decel="4.5" emergencyDecel="3"/> -->)",
                             R"(<vType id="h" apparentDecel="9" emergencyDecel="5"/>)",
                             R"(<vTypeDistribution id="d" decel="9" emergencyDecel="1"/>)",
                             // A child element may set decel (a review of the change: refused).
                             "<vType id=\"c\" emergencyDecel=\"4\">\n  <carFollowing-Krauss decel=\"3\"/>\n</vType>"})
        EXPECT_EQ(problem(fine), "(accepted)") << fine;
}

// SUMO's inputs may be gzipped (bridge/sumo_file.h): read as their text, whatever their name; a
// corrupt or truncated gzip file is an InputError naming it; the inflated text is capped.
TEST(SumoFile, ReadsPlainAndGzippedFilesAsTheirText) {
    const fs::path dir = fresh_dir("sumo-file");
    std::string text = "<net>\n";
    for (int k = 0; k < 2000; ++k) text += "  <connection from=\"e" + std::to_string(k) + "\" to=\"f\" state=\"m\"/>\n";
    text += "</net>";  // no newline at the end
    write_text(dir / "plain.xml.gz", text);  // a plain file whatever its name
    const std::string packed = gzip_bytes(text);
    write_text(dir / "packed.xml", packed);
    EXPECT_FALSE(is_gzip_file((dir / "plain.xml.gz").string()));
    EXPECT_TRUE(is_gzip_file((dir / "packed.xml").string()));
    EXPECT_LT(packed.size(), text.size() / 4);
    for (const char* name : {"plain.xml.gz", "packed.xml"}) {
        const std::string path = (dir / name).string();
        EXPECT_EQ(read_sumo_file(path, 1 << 20, "network"), text) << name;
        SumoFileLines lines(path, "network");
        std::string line, joined;
        int n = 0;
        while (lines.next(line)) joined += (n++ ? "\n" : "") + line;
        EXPECT_EQ(joined, text) << name;
        EXPECT_EQ(n, 2002) << name;
    }
    // Two gzip members (gzip -c a b) are one text, as zlib's gzread and SUMO read them; a byte
    // order mark inside the compressed text is dropped, as from a plain file.
    write_text(dir / "two.xml.gz", gzip_bytes("\xEF\xBB\xBF<a>\n") + gzip_bytes("<b/>\n</a>"));
    EXPECT_EQ(read_sumo_file((dir / "two.xml.gz").string(), 1 << 20, "network"), "<a>\n<b/>\n</a>");
    SumoFileLines two((dir / "two.xml.gz").string(), "network");
    std::string first;
    ASSERT_TRUE(two.next(first));
    EXPECT_EQ(first, "<a>");
    // A byte order mark before gzip's magic bytes makes the file plain text to zlib (and SUMO): both
    // readers give its bytes after the mark (the whole-file reader inflated them; the fuzz target).
    write_text(dir / "bom-then-gzip.xml", "\xEF\xBB\xBF" + gzip_bytes("<a/>"));
    bool gzipped = true;
    EXPECT_EQ(read_sumo_file_within((dir / "bom-then-gzip.xml").string(), 1 << 20, "network", &gzipped).value_or(""),
              gzip_bytes("<a/>"));
    EXPECT_FALSE(gzipped);
    write_text(dir / "cut.xml.gz", packed.substr(0, packed.size() / 2));
    std::vector<std::string> messages;
    try {
        read_sumo_file((dir / "cut.xml.gz").string(), 1 << 20, "network");
    } catch (const InputError& e) {
        messages.push_back(e.what());
    }
    try {
        SumoFileLines lines((dir / "cut.xml.gz").string(), "network");
        for (std::string line; lines.next(line);) {}
    } catch (const InputError& e) {
        messages.push_back(e.what());
    }
    try {
        read_sumo_file((dir / "packed.xml").string(), 10000, "network");  // 21 kB inflated
    } catch (const InputError& e) {
        messages.push_back(e.what());
    }
    EXPECT_FALSE(read_sumo_file_within((dir / "packed.xml").string(), 10000, "network").has_value());  // no error
    EXPECT_EQ(read_sumo_file_within((dir / "packed.xml").string(), 1 << 20, "network").value_or(""), text);
    ASSERT_EQ(messages.size(), 3u);
    for (int k : {0, 1}) EXPECT_NE(messages[k].find("cut.xml.gz"), std::string::npos) << messages[k];
    EXPECT_NE(messages[2].find("packed.xml"), std::string::npos) << messages[2];
    EXPECT_NE(messages[2].find("uncompressed"), std::string::npos) << messages[2];
}

}  // namespace
}  // namespace l2d
