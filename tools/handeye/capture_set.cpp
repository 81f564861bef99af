#include "tools/handeye/capture_set.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "algorithms/core/toml_text.hpp"
#include "tools/handeye/pose_math.hpp"

namespace pickline::handeye {

namespace {

// --- writing -------------------------------------------------------------------------------

std::string poseText(const RigidTransform& t) {
    const QuaternionPose q = toQuaternionPose(t);
    char buf[384];
    std::snprintf(buf, sizeof buf,
                  "{ qw = %.17g, qx = %.17g, qy = %.17g, qz = %.17g, x_mm = %.17g, y_mm = %.17g, "
                  "z_mm = %.17g }",
                  q.qw, q.qx, q.qy, q.qz, q.x_mm, q.y_mm, q.z_mm);
    return buf;
}

void writeCamera(std::ostringstream& out, const char* section, const CameraModel& m) {
    const Intrinsics& k = m.intrinsics;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "[%s]\nwidth = %d\nheight = %d\nfx = %.17g\nfy = %.17g\ncx = %.17g\ncy = %.17g\n"
                  "distortion = [%.17g, %.17g, %.17g, %.17g, %.17g]  # k1, k2, p1, p2, k3\n"
                  "depth_unit_mm = %.17g\n\n",
                  section, k.width, k.height, k.fx, k.fy, k.cx, k.cy, k.distortion[0],
                  k.distortion[1], k.distortion[2], k.distortion[3], k.distortion[4],
                  m.depthUnit_mm);
    out << buf;
}

Status writeText(const std::string& path, const std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr)
        return std::unexpected(
            Error::fromErrno(ErrorCode::kIo, errno, "%s: cannot write", path.c_str()));
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
        return std::unexpected(
            Error::fromErrno(ErrorCode::kIo, errno, "%s: write failed", path.c_str()));
    }
    return {};
}

// --- reading -------------------------------------------------------------------------------

Expected<toml::table> parseFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return PICKLINE_FAIL(ErrorCode::kNotFound, "%s: cannot open the file", path.c_str());
    std::ostringstream text;
    text << in.rdbuf();
    const std::string bytes = text.str();
    // toml++ must not see what it mishandles (algorithms/core/toml_text.hpp).
    std::uint32_t line = 0;
    if (binaryByteOffset(bytes, line) != 0) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%u: not a text file", path.c_str(), line);
    }
    if (nonAsciiOffset(bytes, line) != 0) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%u: non-ASCII text outside a comment",
                             path.c_str(), line);
    }
    toml::parse_result parsed = toml::parse(bytes, path);
    if (!parsed) {
        const toml::parse_error& e = parsed.error();
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%u:%u: %.*s", path.c_str(),
                             e.source().begin.line, e.source().begin.column,
                             static_cast<int>(e.description().size()), e.description().data());
    }
    return std::move(parsed).table();
}

Expected<double> number(const toml::table& t, const char* key, const char* where, double lo,
                        double hi) {
    const std::optional<double> v = t[key].value<double>();
    if (!v) return PICKLINE_FAIL(ErrorCode::kFormat, "%s: number '%s' missing", where, key);
    if (!std::isfinite(*v) || *v < lo || *v > hi) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: %s = %g, allowed %g to %g", where, key,
                             *v, lo, hi);
    }
    return *v;
}

Expected<int> integer(const toml::table& t, const char* key, const char* where, int lo, int hi) {
    const std::optional<std::int64_t> v = t[key].value<std::int64_t>();
    if (!v) return PICKLINE_FAIL(ErrorCode::kFormat, "%s: integer '%s' missing", where, key);
    if (*v < lo || *v > hi) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: %s = %" PRId64 ", allowed %d to %d",
                             where, key, *v, lo, hi);
    }
    return static_cast<int>(*v);
}

#define HANDEYE_GET(var, expr)                           \
    auto var##_ = (expr);                                \
    if (!var##_) return std::unexpected(var##_.error()); \
    const auto var = *var##_

Expected<RigidTransform> readPose(const toml::node_view<const toml::node> node,
                                  const std::string& where) {
    const toml::table* t = node.as_table();
    if (t == nullptr)
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: pose table missing", where.c_str());
    const char* w = where.c_str();
    QuaternionPose q;
    HANDEYE_GET(qw, number(*t, "qw", w, -1.0, 1.0));
    HANDEYE_GET(qx, number(*t, "qx", w, -1.0, 1.0));
    HANDEYE_GET(qy, number(*t, "qy", w, -1.0, 1.0));
    HANDEYE_GET(qz, number(*t, "qz", w, -1.0, 1.0));
    HANDEYE_GET(x, number(*t, "x_mm", w, -1e5, 1e5));
    HANDEYE_GET(y, number(*t, "y_mm", w, -1e5, 1e5));
    HANDEYE_GET(z, number(*t, "z_mm", w, -1e5, 1e5));
    const double norm = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
    if (std::abs(norm - 1.0) > 1e-3) {
        return PICKLINE_FAIL(
            ErrorCode::kInvalidArgument,
            "%s: quaternion (%g, %g, %g, %g) has norm %.6f; a rotation needs a unit quaternion", w,
            qw, qx, qy, qz, norm);
    }
    q = {qw, qx, qy, qz, x, y, z};
    return fromQuaternionPose(q);
}

Expected<CameraModel> readCamera(const toml::table& root, const char* section,
                                 const std::string& file) {
    const toml::table* t = root[section].as_table();
    const std::string where = file + " [" + section + "]";
    if (t == nullptr)
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: section missing", where.c_str());
    const char* w = where.c_str();
    CameraModel m;
    HANDEYE_GET(width, integer(*t, "width", w, 16, 10000));
    HANDEYE_GET(height, integer(*t, "height", w, 16, 10000));
    HANDEYE_GET(fx, number(*t, "fx", w, 1.0, 1e5));
    HANDEYE_GET(fy, number(*t, "fy", w, 1.0, 1e5));
    HANDEYE_GET(cx, number(*t, "cx", w, -1e4, 1e4));
    HANDEYE_GET(cy, number(*t, "cy", w, -1e4, 1e4));
    m.intrinsics = {width, height, fx, fy, cx, cy, {}};
    if (const toml::node* d = t->get("distortion")) {
        const toml::array* a = d->as_array();
        if (a == nullptr || a->size() != 5) {
            return PICKLINE_FAIL(ErrorCode::kFormat,
                                 "%s: distortion must be 5 numbers [k1, k2, p1, p2, k3]", w);
        }
        for (std::size_t i = 0; i < 5; ++i) {
            const std::optional<double> v = (*a)[i].value<double>();
            if (!v || !std::isfinite(*v)) {
                return PICKLINE_FAIL(ErrorCode::kFormat, "%s: distortion[%zu] is not a number", w,
                                     i);
            }
            m.intrinsics.distortion[i] = *v;
        }
    }
    if (t->contains("depth_unit_mm")) {
        HANDEYE_GET(unit, number(*t, "depth_unit_mm", w, 1e-4, 100.0));
        m.depthUnit_mm = unit;
    }
    PICKLINE_TRY(m.validate(w));
    return m;
}

Expected<std::string> imagePath(const toml::table& view, const char* key,
                                const std::string& where) {
    const std::optional<std::string> p = view[key].value<std::string>();
    if (!p) return std::string();
    if (p->empty() || p->front() == '/' || p->find("..") != std::string::npos) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "%s: %s = \"%s\": a path inside the folder is needed", where.c_str(),
                             key, p->c_str());
    }
    return *p;
}

Expected<CaptureView> readView(const toml::table& v, const std::string& where, bool haveColour) {
    CaptureView view;
    HANDEYE_GET(ir, imagePath(v, "ir", where));
    HANDEYE_GET(colour, imagePath(v, "colour", where));
    HANDEYE_GET(depth, imagePath(v, "depth", where));
    view.ir = ir;
    view.colour = colour;
    view.depth = depth;
    if (view.ir.empty() && view.colour.empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: names no image: give ir (calibration) or colour + depth (check)",
                             where.c_str());
    }
    if (!view.colour.empty()) {
        if (view.depth.empty()) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: a check view needs depth beside colour",
                                 where.c_str());
        }
        if (!haveColour) {
            return PICKLINE_FAIL(
                ErrorCode::kFormat,
                "%s: a check view needs [colour_camera] and [ir_from_colour] in the file",
                where.c_str());
        }
        HANDEYE_GET(band, number(v, "band_mm", where.c_str(), 100.0, 5000.0));
        view.band_mm = band;
    }
    HANDEYE_GET(pose, readPose(v["base_from_flange"], where + " base_from_flange"));
    view.baseFromFlange = pose;
    return view;
}

}  // namespace

Status writeCaptureSet(const std::string& folder, const CaptureSet& set) {
    std::ostringstream out;
    out << "# pickline hand-eye capture set (tools/handeye/README.md). Poses: p_to = R(q) p_from + "
           "t, mm.\n\n";
    char buf[256];
    std::snprintf(
        buf, sizeof buf,
        "[board]\ncols = %d       # inner corners per row\nrows = %d       # inner corners per "
        "column\nsquare_mm = %.17g\nmargin_squares = %.17g\n",
        set.board.cols, set.board.rows, set.board.square_mm, set.board.margin_squares);
    out << buf;
    if (set.baseFromBoard) {
        out << "base_from_board = " << poseText(*set.baseFromBoard)
            << "  # measured by touching up the board (eq. 3)\n";
    }
    out << '\n';
    writeCamera(out, "ir_camera", set.irCamera);
    if (set.colourCamera) writeCamera(out, "colour_camera", *set.colourCamera);
    if (set.irFromColour) {
        out << "[ir_from_colour]  # eq. 4: colour camera frame -> IR camera frame\npose = "
            << poseText(*set.irFromColour) << "\n\n";
    }
    for (const CaptureView& v : set.views) {
        out << "[[view]]\n";
        if (!v.ir.empty()) out << "ir = \"" << v.ir << "\"\n";
        if (!v.colour.empty()) {
            std::snprintf(buf, sizeof buf, "band_mm = %.17g\n", v.band_mm);
            out << "colour = \"" << v.colour << "\"\ndepth = \"" << v.depth << "\"\n" << buf;
        }
        out << "base_from_flange = " << poseText(v.baseFromFlange) << "\n\n";
    }
    return writeText(folder + "/" + kViewsFile, out.str());
}

Expected<CaptureSet> readCaptureSet(const std::string& folder) {
    const std::string file = folder + "/" + kViewsFile;
    HANDEYE_GET(root, parseFile(file));
    CaptureSet set;
    const toml::table* board = root["board"].as_table();
    if (board == nullptr)
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: [board] missing", file.c_str());
    const std::string bw = file + " [board]";
    HANDEYE_GET(cols, integer(*board, "cols", bw.c_str(), 2, 40));
    HANDEYE_GET(rows, integer(*board, "rows", bw.c_str(), 2, 40));
    HANDEYE_GET(square, number(*board, "square_mm", bw.c_str(), 1.0, 500.0));
    set.board.cols = cols;
    set.board.rows = rows;
    set.board.square_mm = square;
    if (board->contains("margin_squares")) {
        HANDEYE_GET(margin, number(*board, "margin_squares", bw.c_str(), 0.5, 10.0));
        set.board.margin_squares = margin;
    }
    if (auto s = set.board.validate(); !s)
        return std::unexpected(Error(s.error()).prefix("%s: ", bw.c_str()));
    if (board->contains("base_from_board")) {
        HANDEYE_GET(b, readPose((*board)["base_from_board"], bw + " base_from_board"));
        set.baseFromBoard = b;
    }
    HANDEYE_GET(ir, readCamera(root, "ir_camera", file));
    set.irCamera = ir;
    if (root.contains("colour_camera")) {
        HANDEYE_GET(colour, readCamera(root, "colour_camera", file));
        set.colourCamera = colour;
    }
    if (root.contains("ir_from_colour")) {
        HANDEYE_GET(offset,
                    readPose(root["ir_from_colour"]["pose"], file + " [ir_from_colour] pose"));
        set.irFromColour = offset;
    }
    const toml::array* views = root["view"].as_array();
    if (views == nullptr || views->empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: no [[view]]", file.c_str());
    }
    for (std::size_t i = 0; i < views->size(); ++i) {
        const toml::table* v = (*views)[i].as_table();
        const std::string where = file + " view " + std::to_string(i + 1);
        if (v == nullptr)
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: not a table", where.c_str());
        HANDEYE_GET(view, readView(*v, where, set.colourCamera && set.irFromColour));
        set.views.push_back(view);
    }
    return set;
}

Status writeTruth(const std::string& path, const CaptureTruth& truth) {
    std::ostringstream out;
    out << "# The transforms a simulated capture set was made with (pickline-handeye simulate).\n";
    out << "seed = " << truth.seed << "\n";
    out << "flange_from_ir = " << poseText(truth.flangeFromIr) << "\n";
    out << "base_from_board = " << poseText(truth.baseFromBoard) << "\n";
    return writeText(path, out.str());
}

Expected<CaptureTruth> readTruth(const std::string& path) {
    HANDEYE_GET(root, parseFile(path));
    CaptureTruth truth;
    const std::optional<std::int64_t> seed = root["seed"].value<std::int64_t>();
    if (!seed) return PICKLINE_FAIL(ErrorCode::kFormat, "%s: seed missing", path.c_str());
    truth.seed = static_cast<std::uint64_t>(*seed);
    HANDEYE_GET(f, readPose(root["flange_from_ir"], path + " flange_from_ir"));
    HANDEYE_GET(b, readPose(root["base_from_board"], path + " base_from_board"));
    truth.flangeFromIr = f;
    truth.baseFromBoard = b;
    return truth;
}

}  // namespace pickline::handeye
