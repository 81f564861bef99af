#include "tools/handeye/config_writer.hpp"

#include <array>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace pickline::handeye {

namespace {

struct KeyValue {
    const char* key;
    std::string value;
};

std::array<KeyValue, 8> values(const QuaternionPose& q) {
    auto num = [](double v, int digits) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.*f", digits, v);
        return std::string(buf);
    };
    return {{{"to", "\"flange\""},
             {"qw", num(q.qw, 12)},
             {"qx", num(q.qx, 12)},
             {"qy", num(q.qy, 12)},
             {"qz", num(q.qz, 12)},
             {"x_mm", num(q.x_mm, 6)},
             {"y_mm", num(q.y_mm, 6)},
             {"z_mm", num(q.z_mm, 6)}}};
}

std::string_view trimmed(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() &&
           (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) {
        s.remove_suffix(1);
    }
    return s;
}

// A table header line: "[name]" or "[[name]]", maybe with a comment after it.
bool isHeader(std::string_view line, std::string_view& name) {
    std::string_view t = trimmed(line);
    if (t.empty() || t.front() != '[') return false;
    const std::size_t close = t.find(']');
    if (close == std::string_view::npos) return false;
    name = trimmed(t.substr(1, close - 1));
    if (!name.empty() && name.front() == '[') name = trimmed(name.substr(1));
    return true;
}

// The key of a "key = value" line (bare keys only, as the configuration uses), empty otherwise.
std::string_view keyOf(std::string_view line) {
    const std::string_view t = trimmed(line);
    if (t.empty() || t.front() == '#') return {};
    std::size_t n = 0;
    while (n < t.size() &&
           (std::isalnum(static_cast<unsigned char>(t[n])) != 0 || t[n] == '_' || t[n] == '-'))
        ++n;
    std::size_t eq = n;
    while (eq < t.size() && (t[eq] == ' ' || t[eq] == '\t')) ++eq;
    if (n == 0 || eq >= t.size() || t[eq] != '=') return {};
    return t.substr(0, n);
}

// `line` (without its newline) with the value after '=' replaced, keeping the indentation, the
// spacing around '=', and a trailing comment at its column when the new value fits before it.
std::string replaceValue(std::string_view line, const std::string& value) {
    const std::size_t eq = line.find('=');
    std::size_t start = eq + 1;
    while (start < line.size() && (line[start] == ' ' || line[start] == '\t')) ++start;
    // The old value ends at a '#' outside a string, or at the end of the line.
    std::size_t end = start;
    bool inString = false;
    while (end < line.size()) {
        const char c = line[end];
        if (c == '"' && (end == start || line[end - 1] != '\\')) inString = !inString;
        if (c == '#' && !inString) break;
        ++end;
    }
    std::string out(line.substr(0, start));
    out += value;
    if (end < line.size()) {
        const std::size_t column = end;  // where the comment stood
        const std::size_t at = out.size();
        out.append(column > at ? column - at : 1, ' ');
        out += line.substr(end);
    }
    return out;
}

struct Line {
    std::string_view body;  // without the line break
    std::string_view eol;   // "\n", "\r\n" or empty at the end of the file
};

std::vector<Line> splitLines(std::string_view text) {
    std::vector<Line> lines;
    std::size_t pos = 0;
    while (pos < text.size()) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string_view::npos) {
            lines.push_back({text.substr(pos), {}});
            break;
        }
        std::size_t bodyEnd = nl;
        if (bodyEnd > pos && text[bodyEnd - 1] == '\r') --bodyEnd;
        lines.push_back({text.substr(pos, bodyEnd - pos), text.substr(bodyEnd, nl + 1 - bodyEnd)});
        pos = nl + 1;
    }
    return lines;
}

}  // namespace

std::string handEyeBlock(const QuaternionPose& flangeFromCamera) {
    std::string out = "[hand_eye]\n";
    for (const KeyValue& kv : values(flangeFromCamera)) {
        out += kv.key;
        out += " = ";
        out += kv.value;
        out += '\n';
    }
    return out;
}

Expected<std::string> rewriteHandEye(std::string_view text,
                                     const QuaternionPose& flangeFromCamera) {
    const std::array<KeyValue, 8> kv = values(flangeFromCamera);
    const std::vector<Line> lines = splitLines(text);
    std::string_view eolStyle = "\n";
    for (const Line& l : lines) {
        if (!l.eol.empty()) {
            eolStyle = l.eol;
            break;
        }
    }
    // The section: its header line and the line after its last key.
    std::size_t header = lines.size();
    std::size_t sectionEnd = lines.size();
    for (std::size_t i = 0; i < lines.size(); ++i) {
        std::string_view name;
        if (!isHeader(lines[i].body, name)) continue;
        if (header < lines.size() && sectionEnd == lines.size()) sectionEnd = i;
        if (name == "hand_eye") {
            if (header < lines.size()) {
                return PICKLINE_FAIL(ErrorCode::kParse,
                                     "line %zu: [hand_eye] a second time (first on line %zu)",
                                     i + 1, header + 1);
            }
            header = i;
        }
    }
    std::array<bool, 8> done{};
    std::string out;
    if (header == lines.size()) {
        out.assign(text);
        if (!out.empty() && out.back() != '\n') out += eolStyle;
        if (!out.empty()) out += eolStyle;
        std::string block = handEyeBlock(flangeFromCamera);
        if (eolStyle != "\n") {
            std::string converted;
            for (char c : block) {
                if (c == '\n')
                    converted += eolStyle;
                else
                    converted += c;
            }
            block = converted;
        }
        return out + block;
    }
    std::size_t lastKey = header;
    for (std::size_t i = header + 1; i < sectionEnd; ++i) {
        if (!keyOf(lines[i].body).empty()) lastKey = i;
    }
    for (std::size_t i = 0; i < lines.size(); ++i) {
        std::string body(lines[i].body);
        if (i > header && i < sectionEnd) {
            const std::string_view key = keyOf(lines[i].body);
            for (std::size_t k = 0; k < kv.size(); ++k) {
                if (key != kv[k].key) continue;
                if (done[k]) {
                    return PICKLINE_FAIL(ErrorCode::kParse, "line %zu: hand_eye.%s a second time",
                                         i + 1, kv[k].key);
                }
                done[k] = true;
                body = replaceValue(lines[i].body, kv[k].value);
            }
        }
        out += body;
        out += lines[i].eol;
        if (i == lastKey) {
            if (lines[i].eol.empty()) out += eolStyle;
            for (std::size_t k = 0; k < kv.size(); ++k) {
                if (done[k]) continue;
                // Every key line of the section is behind us here: what is missing goes after it.
                out += kv[k].key;
                out += " = ";
                out += kv[k].value;
                out += eolStyle;
                done[k] = true;
            }
        }
    }
    return out;
}

Status rewriteHandEyeFile(const std::string& path, const QuaternionPose& flangeFromCamera) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return PICKLINE_FAIL(ErrorCode::kNotFound, "%s: cannot open the configuration",
                             path.c_str());
    std::ostringstream text;
    text << in.rdbuf();
    auto rewritten = rewriteHandEye(text.str(), flangeFromCamera);
    if (!rewritten) return std::unexpected(rewritten.error().prefix("%s: ", path.c_str()));
    const std::string temp = path + ".handeye-new";
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (f == nullptr)
        return std::unexpected(
            Error::fromErrno(ErrorCode::kIo, errno, "%s: cannot write", temp.c_str()));
    const bool ok = std::fwrite(rewritten->data(), 1, rewritten->size(), f) == rewritten->size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed || std::rename(temp.c_str(), path.c_str()) != 0) {
        const int saved = errno;
        std::remove(temp.c_str());
        return std::unexpected(
            Error::fromErrno(ErrorCode::kIo, saved, "%s: cannot replace the file", path.c_str()));
    }
    return {};
}

}  // namespace pickline::handeye
