// Strict readers for OBJ, OFF, PLY and STL, and writers for the same formats.
//
// Mesh files come from anywhere, and OpenMesh's own readers drop data, hang or corrupt the heap
// on malformed input (../shared/TOOLCHAIN.md), so every byte is parsed here, every value checked,
// and every problem reported as InputError "file:line: problem" (binary formats: "file: byte N:
// problem"). Counts in headers are checked against the size of the file before anything is
// reserved, so no header can make us allocate more than the file could hold. docs/mesh-formats.md
// lists what is accepted.
#include "scene/mesh_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/error.h"

namespace shadelab {
namespace {

constexpr uint64_t kMaxElements = 50'000'000;         // vertices or faces per file
constexpr double kMaxCoordinate = 1e15;               // |x| beyond this is rejected
constexpr uintmax_t kMaxFileBytes = 4ull << 30;        // 4 GiB

std::string Str(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

// ---------------------------------------------------------------------------------------------
// Shared checks and the mesh under construction

// Where a problem is: a line of a text file, or a byte offset (and element) of a binary one.
struct Where {
    const std::string& file;
    [[noreturn]] void Line(long line, const std::string& what) const { throw InputError(file, line, what); }
    [[noreturn]] void Byte(size_t byte, const std::string& what) const {
        throw InputError(file, "byte " + std::to_string(byte) + ": " + what);
    }
    [[noreturn]] void File(const std::string& what) const { throw InputError(file, what); }
};

// A problem message without a location; the caller adds it.
std::string CoordinateProblem(double v) {
    if (std::isnan(v)) return "coordinate is NaN";
    if (std::isinf(v)) return "coordinate is infinite";
    if (std::fabs(v) > kMaxCoordinate)
        return "coordinate " + Str(v) + " is too large (|value| > 1e15)";
    return {};
}

// Repeated corner in a polygon: returns the repeated vertex or -1.
int64_t RepeatedCorner(const uint32_t* c, size_t n) {
    if (n <= 16) {
        for (size_t i = 0; i < n; ++i)
            for (size_t j = i + 1; j < n; ++j)
                if (c[i] == c[j]) return c[i];
        return -1;
    }
    std::vector<uint32_t> s(c, c + n);
    std::sort(s.begin(), s.end());
    auto it = std::adjacent_find(s.begin(), s.end());
    return it == s.end() ? -1 : int64_t(*it);
}

// Checks a polygon's corners; returns a problem message or "".
std::string FaceProblem(const uint32_t* c, size_t n) {
    if (n < 3) return "face has " + std::to_string(n) + " corner" + (n == 1 ? "" : "s") +
                      " (a face needs at least 3)";
    int64_t rep = RepeatedCorner(c, n);
    if (rep >= 0) return "face uses vertex " + std::to_string(rep) + " twice";
    return {};
}

// The mesh being read. Normals are kept only when every vertex got one from the file.
struct Builder {
    Mesh mesh;
    std::vector<Vec3> file_normals;  // per vertex, when the format gives them
    std::vector<bool> has_normal;

    Mesh Finish(const Where& where, bool use_file_normals) {
        if (mesh.positions.empty()) where.File("contains no vertices");
        if (mesh.face_start.empty()) where.File("contains no faces (only points: nothing to shade)");
        ValidateMesh(mesh, where.file);  // the readers already checked; this is the invariant
        ComputeFaceNormals(mesh);
        bool keep = use_file_normals && file_normals.size() == mesh.positions.size();
        if (keep)
            for (size_t v = 0; v < file_normals.size() && keep; ++v)
                keep = (has_normal.empty() || has_normal[v]) && glm::dot(file_normals[v], file_normals[v]) > 0.0f;
        if (keep) {
            mesh.normals.resize(file_normals.size());
            for (size_t v = 0; v < file_normals.size() && keep; ++v) {
                // A normal that overflowed float (inf) or whose squared length does (1e30, 0, 0)
                // normalizes to NaN or zero (found by fuzz_mesh_ply): recompute the file's normals.
                Vec3 n = glm::normalize(file_normals[v]);
                keep = IsFinite(n) && glm::dot(n, n) > 0.5f;
                if (keep) mesh.normals[v] = n;
            }
        }
        if (!keep) ComputeVertexNormals(mesh, NormalWeighting::Unweighted);  // [Eq 14-37]
        return std::move(mesh);
    }
};

// ---------------------------------------------------------------------------------------------
// Text scanning

class LineReader {
public:
    LineReader(std::string_view text, size_t start, long first_line, const Where& where)
        : text_(text), pos_(start), line_(first_line - 1), where_(where) {}

    // Next line without its end-of-line; false at the end of the text.
    bool Next(std::string_view& out) {
        if (pos_ >= text_.size()) return false;
        size_t end = text_.find('\n', pos_);
        if (end == std::string_view::npos) end = text_.size();
        out = text_.substr(pos_, end - pos_);
        pos_ = end + 1;
        ++line_;
        if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
        if (out.find('\0') != std::string_view::npos)
            where_.Line(line_, "binary data (NUL byte) in a text file");
        return true;
    }
    long line() const { return line_; }
    size_t pos() const { return std::min(pos_, text_.size()); }

private:
    std::string_view text_;
    size_t pos_;
    long line_;
    const Where& where_;
};

// Splits on blanks; stops at '#' when comments are allowed.
void Tokenize(std::string_view line, std::vector<std::string_view>& tokens, bool hash_comments) {
    tokens.clear();
    size_t i = 0, n = line.size();
    while (i < n) {
        while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\v' || line[i] == '\f')) ++i;
        if (i >= n) break;
        if (hash_comments && line[i] == '#') break;
        size_t j = i;
        while (j < n && line[j] != ' ' && line[j] != '\t' && line[j] != '\v' && line[j] != '\f' &&
               !(hash_comments && line[j] == '#'))
            ++j;
        tokens.push_back(line.substr(i, j - i));
        i = j;
    }
}

std::string Quote(std::string_view t) {
    std::string s;
    for (char c : t.substr(0, 40)) s += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
    if (t.size() > 40) s += "...";
    return "'" + s + "'";
}

bool ParseDouble(std::string_view t, double& out) {
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    if (t.empty()) return false;
    auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    if (r.ec == std::errc::result_out_of_range) {
        // from_chars reports overflow without a value: it is a huge (or tiny) number.
        double sign = t[0] == '-' ? -1.0 : 1.0;
        bool tiny = t.find_first_of("eE") != std::string_view::npos &&
                    t.find('-', t.find_first_of("eE")) != std::string_view::npos;
        out = tiny ? 0.0 : sign * std::numeric_limits<double>::infinity();
        return r.ptr == t.data() + t.size();
    }
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool ParseInt(std::string_view t, int64_t& out) {
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    if (t.empty()) return false;
    auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

double Coordinate(std::string_view t, const Where& where, long line) {
    double v;
    if (!ParseDouble(t, v)) where.Line(line, Quote(t) + " is not a number");
    std::string p = CoordinateProblem(v);
    if (!p.empty()) where.Line(line, p);
    return v;
}

int64_t Integer(std::string_view t, const Where& where, long line, const char* what) {
    int64_t v;
    if (!ParseInt(t, v)) where.Line(line, std::string(what) + " " + Quote(t) + " is not an integer");
    return v;
}

bool EqualsNoCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
            return false;
    return true;
}

void CheckCount(uint64_t count, const char* what, const Where& where, long line) {
    if (count > kMaxElements)
        where.Line(line, std::to_string(count) + " " + what + " is more than the limit of 50 million");
}

// ---------------------------------------------------------------------------------------------
// OBJ: v, vn, vt, f (v, v/vt, v//vn, v/vt/vn; negative = relative), other statements ignored.

bool KnownObjStatement(std::string_view k) {
    static const char* known[] = {"vp", "l", "p", "o", "g", "s", "usemtl", "mtllib", "maplib", "usemap",
                                  "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm",
                                  "trim", "hole", "scrv", "sp", "end", "con", "mg", "bevel",
                                  "c_interp", "d_interp", "lod", "shadow_obj", "trace_obj", "ctech",
                                  "stech", "call", "csh"};
    for (const char* s : known)
        if (k == s) return true;
    return false;
}

Mesh ParseObj(const std::string& bytes, const Where& where) {
    Builder b;
    std::vector<Vec3> vn;
    size_t vt_count = 0;
    std::vector<int64_t> vertex_vn;  // per vertex: the vn index its corners use, -1 none, -2 mixed
    bool every_corner_has_vn = true;
    LineReader reader(bytes, 0, 1, where);
    std::string_view line;
    std::vector<std::string_view> tok;
    std::vector<uint32_t> corners;
    std::vector<int64_t> corner_vn;

    // Resolves an OBJ index (1-based, or negative relative to the `count` defined so far).
    auto resolve = [&](std::string_view t, size_t count, const char* kind, long ln) -> uint32_t {
        int64_t i;
        if (!ParseInt(t, i)) where.Line(ln, std::string(kind) + " index " + Quote(t) + " is not an integer");
        if (i == 0) where.Line(ln, std::string(kind) + " index 0 (OBJ indices start at 1)");
        int64_t r = i > 0 ? i - 1 : int64_t(count) + i;
        if (r < 0 || r >= int64_t(count))
            where.Line(ln, std::string(kind) + " index " + std::to_string(i) + " is out of range (" +
                               std::to_string(count) + " defined so far)");
        return uint32_t(r);
    };

    while (reader.Next(line)) {
        Tokenize(line, tok, true);
        if (tok.empty()) continue;
        const long ln = reader.line();
        std::string_view key = tok[0];
        if (key == "v") {
            // x y z, optionally w or an r g b colour (all numbers).
            if (tok.size() < 4) where.Line(ln, "vertex needs 3 coordinates, found " + std::to_string(tok.size() - 1));
            if (tok.size() > 8) where.Line(ln, "vertex has " + std::to_string(tok.size() - 1) + " values (at most 7)");
            double x = Coordinate(tok[1], where, ln), y = Coordinate(tok[2], where, ln),
                   z = Coordinate(tok[3], where, ln);
            for (size_t k = 4; k < tok.size(); ++k) Coordinate(tok[k], where, ln);
            CheckCount(b.mesh.positions.size() + 1, "vertices", where, ln);
            b.mesh.positions.emplace_back(float(x), float(y), float(z));
            vertex_vn.push_back(-1);
        } else if (key == "vn") {
            if (tok.size() != 4) where.Line(ln, "normal needs 3 values, found " + std::to_string(tok.size() - 1));
            double x = Coordinate(tok[1], where, ln), y = Coordinate(tok[2], where, ln),
                   z = Coordinate(tok[3], where, ln);
            CheckCount(vn.size() + 1, "normals", where, ln);
            vn.emplace_back(float(x), float(y), float(z));
        } else if (key == "vt") {
            if (tok.size() < 2 || tok.size() > 4)
                where.Line(ln, "texture coordinate needs 1 to 3 values, found " + std::to_string(tok.size() - 1));
            for (size_t k = 1; k < tok.size(); ++k) Coordinate(tok[k], where, ln);
            CheckCount(++vt_count, "texture coordinates", where, ln);
        } else if (key == "f" || key == "fo") {
            corners.clear();
            corner_vn.clear();
            for (size_t k = 1; k < tok.size(); ++k) {
                std::string_view t = tok[k];
                size_t s1 = t.find('/');
                std::string_view pv = t.substr(0, s1), pt, pn;
                if (s1 != std::string_view::npos) {
                    std::string_view rest = t.substr(s1 + 1);
                    size_t s2 = rest.find('/');
                    pt = rest.substr(0, s2);
                    if (s2 != std::string_view::npos) {
                        pn = rest.substr(s2 + 1);
                        if (pn.empty() || pn.find('/') != std::string_view::npos)
                            where.Line(ln, "bad face corner " + Quote(t));
                    }
                    if (pt.empty() && pn.empty()) where.Line(ln, "bad face corner " + Quote(t));
                }
                if (pv.empty()) where.Line(ln, "bad face corner " + Quote(t));
                corners.push_back(resolve(pv, b.mesh.positions.size(), "vertex", ln));
                if (!pt.empty()) resolve(pt, vt_count, "texture coordinate", ln);
                corner_vn.push_back(pn.empty() ? -1 : int64_t(resolve(pn, vn.size(), "normal", ln)));
            }
            std::string p = FaceProblem(corners.data(), corners.size());
            if (!p.empty()) {
                // Report the file's own (1-based) number for a repeated vertex.
                int64_t rep = corners.size() >= 3 ? RepeatedCorner(corners.data(), corners.size()) : -1;
                if (rep >= 0) p = "face uses vertex " + std::to_string(rep + 1) + " twice";
                where.Line(ln, p);
            }
            CheckCount(b.mesh.FaceCount() + 1, "faces", where, ln);
            b.mesh.AddFace(corners.data(), corners.size());
            for (size_t k = 0; k < corners.size(); ++k) {
                int64_t& slot = vertex_vn[corners[k]];
                if (corner_vn[k] < 0) every_corner_has_vn = false;
                else if (slot == -1) slot = corner_vn[k];
                else if (slot >= 0 && slot != corner_vn[k] && vn[size_t(slot)] != vn[size_t(corner_vn[k])])
                    slot = -2;  // this vertex's corners disagree: the file's normals cannot be kept
            }
        } else if (KnownObjStatement(key)) {
            continue;  // groups, materials, smoothing, lines, free-form data: not geometry we use
        } else {
            where.Line(ln, "unknown statement " + Quote(key) + " (not an OBJ file?)");
        }
    }
    // File normals: kept when every corner names one and each vertex's corners agree.
    bool use = every_corner_has_vn && !vn.empty() && b.mesh.FaceCount() > 0;
    if (use) {
        b.file_normals.assign(b.mesh.positions.size(), Vec3(0.0f));
        b.has_normal.assign(b.mesh.positions.size(), false);
        for (size_t v = 0; v < vertex_vn.size() && use; ++v) {
            if (vertex_vn[v] == -2) use = false;
            else if (vertex_vn[v] >= 0) {
                b.file_normals[v] = vn[vertex_vn[v]];
                b.has_normal[v] = true;
            }
        }
        // Vertices used by no face have no normal to keep: give them (0,0,1) and keep the rest.
        for (size_t v = 0; v < vertex_vn.size() && use; ++v)
            if (vertex_vn[v] == -1) {
                b.file_normals[v] = Vec3(0.0f, 0.0f, 1.0f);
                b.has_normal[v] = true;
            }
    }
    return b.Finish(where, use);
}

// ---------------------------------------------------------------------------------------------
// OFF: [ST][C][N]OFF, counts "V F [E]", V vertex lines, F face lines "n i0 .. i(n-1) [colour]".

Mesh ParseOff(const std::string& bytes, const Where& where) {
    LineReader reader(bytes, 0, 1, where);
    std::string_view line;
    std::vector<std::string_view> tok;
    auto next_tokens = [&]() {
        while (reader.Next(line)) {
            Tokenize(line, tok, true);
            if (!tok.empty()) return true;
        }
        return false;
    };
    if (!next_tokens()) where.Line(reader.line(), "no OFF header (file has only blanks or comments)");
    // Header keyword.
    std::string_view key = tok[0];
    bool st = false, color = false, normal = false;
    {
        std::string_view k = key;
        if (k.substr(0, 2) == "ST") { st = true; k.remove_prefix(2); }
        if (k.substr(0, 1) == "C") { color = true; k.remove_prefix(1); }
        if (k.substr(0, 1) == "N") { normal = true; k.remove_prefix(1); }
        if (k == "4OFF" || k == "nOFF" || k.ends_with("4OFF") || k.ends_with("nOFF"))
            where.Line(reader.line(), "4D and n-dimensional OFF (" + Quote(key) + ") are not supported");
        if (k != "OFF") where.Line(reader.line(), "not an OFF file: first word is " + Quote(key) + ", expected OFF");
    }
    std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
    if (counts.size() == 1 && counts[0] == "BINARY") where.Line(reader.line(), "binary OFF is not supported");
    long count_line = reader.line();
    if (counts.empty()) {
        if (!next_tokens()) where.Line(reader.line(), "file ends before the vertex and face counts");
        counts = tok;
        count_line = reader.line();
    }
    if (counts.size() < 2 || counts.size() > 3)
        where.Line(count_line, "expected 'vertices faces [edges]' counts, found " + std::to_string(counts.size()) + " values");
    int64_t nv = Integer(counts[0], where, count_line, "vertex count");
    int64_t nf = Integer(counts[1], where, count_line, "face count");
    if (counts.size() == 3) Integer(counts[2], where, count_line, "edge count");
    if (nv < 0 || nf < 0) where.Line(count_line, "negative count");
    CheckCount(uint64_t(nv), "vertices", where, count_line);
    CheckCount(uint64_t(nf), "faces", where, count_line);
    // Each vertex line takes at least 6 bytes ("0 0 0\n"), each face line at least 8 ("3 0 1 2\n").
    const uint64_t remaining = bytes.size() - reader.pos();
    if (uint64_t(nv) * 6 + uint64_t(nf) * 8 > remaining + 1)
        where.Line(count_line, "header promises " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                   " faces, but only " + std::to_string(remaining) + " bytes follow (header lies?)");

    Builder b;
    b.mesh.positions.reserve(size_t(nv));
    if (normal) b.file_normals.reserve(size_t(nv));
    const size_t base = 3 + (normal ? 3 : 0) + (st ? 2 : 0);
    for (int64_t v = 0; v < nv; ++v) {
        if (!next_tokens())
            where.Line(reader.line(), "file ends after " + std::to_string(v) + " of " + std::to_string(nv) +
                                          " vertices (truncated, or the header count is too large)");
        const long ln = reader.line();
        if (tok.size() < base || tok.size() > base + 4 || (color && tok.size() < base + 3))
            where.Line(ln, "vertex " + std::to_string(v) + ": expected " + std::to_string(base) +
                               (color ? "+3 or 4 colour" : "") + " values, found " + std::to_string(tok.size()));
        double x = Coordinate(tok[0], where, ln), y = Coordinate(tok[1], where, ln), z = Coordinate(tok[2], where, ln);
        for (size_t k = 3; k < tok.size(); ++k) Coordinate(tok[k], where, ln);
        b.mesh.positions.emplace_back(float(x), float(y), float(z));
        if (normal) {
            double a = Coordinate(tok[3], where, ln), c = Coordinate(tok[4], where, ln), d = Coordinate(tok[5], where, ln);
            b.file_normals.emplace_back(float(a), float(c), float(d));
        }
    }
    b.mesh.face_start.reserve(size_t(nf) + 1);
    std::vector<uint32_t> corners;
    for (int64_t f = 0; f < nf; ++f) {
        if (!next_tokens())
            where.Line(reader.line(), "file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                                          " faces (truncated, or the header count is too large)");
        const long ln = reader.line();
        int64_t n = Integer(tok[0], where, ln, "face vertex count");
        if (n < 0) where.Line(ln, "face " + std::to_string(f) + ": negative vertex count " + std::to_string(n));
        if (n < 3) where.Line(ln, "face " + std::to_string(f) + ": " + std::to_string(n) + " corners (a face needs at least 3)");
        if (int64_t(tok.size()) - 1 < n)
            where.Line(ln, "face " + std::to_string(f) + " says " + std::to_string(n) + " corners but the line has " +
                               std::to_string(tok.size() - 1) + " indices");
        if (int64_t(tok.size()) - 1 - n > 4)
            where.Line(ln, "face " + std::to_string(f) + ": " + std::to_string(tok.size() - 1 - n) +
                               " values after the indices (at most a 4-value colour)");
        corners.clear();
        for (int64_t k = 1; k <= n; ++k) {
            int64_t i = Integer(tok[k], where, ln, "vertex index");
            if (i < 0 || i >= nv)
                where.Line(ln, "face " + std::to_string(f) + ": vertex index " + std::to_string(i) +
                                   " is out of range (0.." + std::to_string(nv - 1) + ")");
            corners.push_back(uint32_t(i));
        }
        for (size_t k = size_t(n) + 1; k < tok.size(); ++k) Coordinate(tok[k], where, ln);
        std::string p = FaceProblem(corners.data(), corners.size());
        if (!p.empty()) where.Line(ln, "face " + std::to_string(f) + ": " + p);
        b.mesh.AddFace(corners.data(), corners.size());
    }
    if (next_tokens())
        where.Line(reader.line(), "data after the last face (the header says " + std::to_string(nf) + " faces)");
    return b.Finish(where, normal);
}

// ---------------------------------------------------------------------------------------------
// PLY: ascii, binary_little_endian, binary_big_endian 1.0.

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool PlyTypeFromName(std::string_view s, PlyType& t) {
    static const std::pair<const char*, PlyType> names[] = {
        {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
        {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
        {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
        {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
        {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64}};
    for (const auto& [n, type] : names)
        if (s == n) {
            t = type;
            return true;
        }
    return false;
}

size_t PlySize(PlyType t) {
    switch (t) {
        case PlyType::Int8: case PlyType::UInt8: return 1;
        case PlyType::Int16: case PlyType::UInt16: return 2;
        case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
        case PlyType::Float64: return 8;
    }
    return 0;
}

bool PlyIsInteger(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;  // the value type (list: the item type)
    bool list = false;
    PlyType count_type = PlyType::UInt8;
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> props;
    long line = 0;
};

enum class PlyFormat { Ascii, BinaryLE, BinaryBE };

// Reads binary values with bounds checks.
class BinaryReader {
public:
    BinaryReader(const std::string& bytes, size_t start, bool big_endian, const Where& where)
        : data_(reinterpret_cast<const unsigned char*>(bytes.data())), size_(bytes.size()), pos_(start),
          swap_(big_endian != (std::endian::native == std::endian::big)), where_(where) {}

    size_t pos() const { return pos_; }
    size_t left() const { return size_ - pos_; }
    void Need(size_t n, const std::string& context) const {
        if (n > size_ - pos_)
            where_.Byte(pos_, context + ": file ends early (truncated, or the header count is too large)");
    }
    void Skip(size_t n, const std::string& context) {
        Need(n, context);
        pos_ += n;
    }
    template <class T>
    T Raw() {
        unsigned char b[sizeof(T)];
        std::memcpy(b, data_ + pos_, sizeof(T));
        if (swap_) std::reverse(b, b + sizeof(T));
        T v;
        std::memcpy(&v, b, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    // One value of a PLY type, as a double (every PLY integer fits exactly).
    double Value(PlyType t, const std::string& context) {
        Need(PlySize(t), context);
        switch (t) {
            case PlyType::Int8: return Raw<int8_t>();
            case PlyType::UInt8: return Raw<uint8_t>();
            case PlyType::Int16: return Raw<int16_t>();
            case PlyType::UInt16: return Raw<uint16_t>();
            case PlyType::Int32: return Raw<int32_t>();
            case PlyType::UInt32: return Raw<uint32_t>();
            case PlyType::Float32: return Raw<float>();
            case PlyType::Float64: return Raw<double>();
        }
        return 0.0;
    }

private:
    const unsigned char* data_;
    size_t size_, pos_;
    bool swap_;
    const Where& where_;
};

Mesh ParsePly(const std::string& bytes, const Where& where) {
    // --- Header
    if (bytes.compare(0, 4, "ply\n") != 0 && bytes.compare(0, 5, "ply\r\n") != 0)
        where.Line(1, "not a PLY file (it does not start with 'ply')");
    size_t header_end = std::string::npos;
    {
        // end_header must be a line of its own within the first megabyte.
        size_t p = bytes.find("end_header", 0);
        while (p != std::string::npos && p < (1u << 20)) {
            bool line_start = p > 0 && bytes[p - 1] == '\n';
            size_t after = p + 10;
            while (after < bytes.size() && (bytes[after] == ' ' || bytes[after] == '\t' || bytes[after] == '\r')) ++after;
            if (line_start && (after >= bytes.size() || bytes[after] == '\n')) {
                header_end = after < bytes.size() ? after + 1 : after;
                break;
            }
            p = bytes.find("end_header", p + 1);
        }
    }
    if (header_end == std::string::npos) where.Line(1, "PLY header has no end_header line");
    std::string_view header(bytes.data(), header_end);
    LineReader reader(header, 0, 1, where);
    std::string_view line;
    std::vector<std::string_view> tok;
    reader.Next(line);  // "ply"
    bool have_format = false;
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
    while (reader.Next(line)) {
        Tokenize(line, tok, false);
        const long ln = reader.line();
        if (tok.empty()) continue;
        if (tok[0] == "comment" || tok[0] == "obj_info") continue;
        if (tok[0] == "end_header") break;
        if (tok[0] == "format") {
            if (tok.size() != 3) where.Line(ln, "format line needs a format and a version");
            if (tok[1] == "ascii") format = PlyFormat::Ascii;
            else if (tok[1] == "binary_little_endian") format = PlyFormat::BinaryLE;
            else if (tok[1] == "binary_big_endian") format = PlyFormat::BinaryBE;
            else where.Line(ln, "unknown PLY format " + Quote(tok[1]));
            if (tok[2] != "1.0") where.Line(ln, "unsupported PLY version " + Quote(tok[2]));
            have_format = true;
        } else if (tok[0] == "element") {
            if (!have_format) where.Line(ln, "element before the format line");
            if (tok.size() != 3) where.Line(ln, "element line needs a name and a count");
            int64_t count = Integer(tok[2], where, ln, "element count");
            if (count < 0) where.Line(ln, "negative element count " + std::to_string(count));
            if (uint64_t(count) > kMaxElements)
                where.Line(ln, std::to_string(count) + " " + std::string(tok[1]) +
                                   " elements is more than the limit of 50 million");
            elements.push_back({std::string(tok[1]), uint64_t(count), {}, ln});
        } else if (tok[0] == "property") {
            if (elements.empty()) where.Line(ln, "property before any element");
            PlyProperty p;
            if (tok.size() >= 2 && tok[1] == "list") {
                if (tok.size() != 5) where.Line(ln, "list property needs a count type, an item type and a name");
                if (!PlyTypeFromName(tok[2], p.count_type)) where.Line(ln, "unknown type " + Quote(tok[2]));
                if (!PlyTypeFromName(tok[3], p.type)) where.Line(ln, "unknown type " + Quote(tok[3]));
                if (!PlyIsInteger(p.count_type)) where.Line(ln, "list count type must be an integer type");
                p.list = true;
                p.name = tok[4];
            } else {
                if (tok.size() != 3) where.Line(ln, "property line needs a type and a name");
                if (!PlyTypeFromName(tok[1], p.type)) where.Line(ln, "unknown type " + Quote(tok[1]));
                p.name = tok[2];
            }
            elements.back().props.push_back(p);
        } else {
            where.Line(ln, "unknown header line starting with " + Quote(tok[0]));
        }
    }
    if (!have_format) where.Line(1, "PLY header has no format line");
    const long data_line = reader.line() + 1;

    // --- Which properties we read
    const PlyElement* vertex = nullptr;
    const PlyElement* face = nullptr;
    int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iface = -1;
    for (const PlyElement& e : elements) {
        if (e.name == "vertex") {
            if (vertex) where.Line(e.line, "second vertex element");
            vertex = &e;
            for (size_t k = 0; k < e.props.size(); ++k) {
                const PlyProperty& p = e.props[k];
                int* slot = p.name == "x" ? &ix : p.name == "y" ? &iy : p.name == "z" ? &iz : p.name == "nx" ? &inx
                          : p.name == "ny" ? &iny : p.name == "nz" ? &inz : nullptr;
                if (!slot) continue;
                if (p.list) where.Line(e.line, "vertex property " + p.name + " is a list");
                *slot = int(k);
            }
            if (ix < 0 || iy < 0 || iz < 0) where.Line(e.line, "vertex element lacks x, y or z");
        } else if (e.name == "face") {
            if (face) where.Line(e.line, "second face element");
            face = &e;
            for (size_t k = 0; k < e.props.size(); ++k)
                if (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index") {
                    if (!e.props[k].list) where.Line(e.line, "face " + e.props[k].name + " is not a list");
                    if (!PlyIsInteger(e.props[k].type)) where.Line(e.line, "face indices must be an integer type");
                    iface = int(k);
                }
            if (iface < 0) where.Line(e.line, "face element has no vertex_indices list");
        }
    }
    if (!vertex) where.Line(1, "PLY file has no vertex element");
    const bool normals = inx >= 0 && iny >= 0 && inz >= 0;
    const uint64_t nv = vertex->count, nf = face ? face->count : 0;

    // --- Counts against the file size, before reserving anything: each scalar takes at least
    // its size (binary) or 2 bytes (ascii "0 "); each face list at least a count and 3 indices.
    {
        const bool ascii = format == PlyFormat::Ascii;
        long double need = 0;
        for (const PlyElement& e : elements) {
            uint64_t per = 0;
            for (size_t k = 0; k < e.props.size(); ++k) {
                const PlyProperty& p = e.props[k];
                bool indices = &e == face && int(k) == iface;
                if (p.list) per += ascii ? 2 + (indices ? 6 : 0) : PlySize(p.count_type) + (indices ? 3 * PlySize(p.type) : 0);
                else per += ascii ? 2 : PlySize(p.type);
            }
            need += (long double)per * e.count;
        }
        const uint64_t have = bytes.size() - header_end;
        if (need > have + 1)
            where.Line(data_line, "header promises " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                      " faces (at least " + Str(double(need)) + " bytes), but only " +
                                      std::to_string(have) + " bytes follow the header (truncated, or the header lies)");
    }

    Builder b;
    b.mesh.positions.reserve(nv);
    if (normals) b.file_normals.reserve(nv);
    b.mesh.face_start.reserve(nf + 1);
    std::vector<uint32_t> corners;
    std::vector<double> values;

    auto add_vertex = [&](const std::vector<double>& v, auto&& fail) {
        for (int k : {ix, iy, iz}) {
            std::string p = CoordinateProblem(v[k]);
            if (!p.empty()) fail(p);
        }
        b.mesh.positions.emplace_back(float(v[ix]), float(v[iy]), float(v[iz]));
        if (normals) {
            for (int k : {inx, iny, inz})
                if (!std::isfinite(v[k])) fail("normal is not finite");
            b.file_normals.emplace_back(float(v[inx]), float(v[iny]), float(v[inz]));
        }
    };
    auto add_face = [&](auto&& fail) {
        std::string p = FaceProblem(corners.data(), corners.size());
        if (!p.empty()) fail(p);
        b.mesh.AddFace(corners.data(), corners.size());
    };
    auto index = [&](double v, auto&& fail) -> uint32_t {
        if (v < 0 || v >= double(nv))
            fail("vertex index " + Str(v) + " is out of range (0.." + std::to_string(int64_t(nv) - 1) + ")");
        return uint32_t(v);
    };

    if (format == PlyFormat::Ascii) {
        LineReader data(bytes, header_end, data_line, where);
        auto next_tokens = [&]() {
            while (data.Next(line)) {
                Tokenize(line, tok, false);
                if (!tok.empty()) return true;
            }
            return false;
        };
        for (const PlyElement& e : elements) {
            const bool is_vertex = &e == vertex, is_face = &e == face;
            for (uint64_t i = 0; i < e.count; ++i) {
                if (!next_tokens())
                    where.Line(data.line(), "file ends after " + std::to_string(i) + " of " + std::to_string(e.count) +
                                                " " + e.name + " elements (truncated, or the header count is too large)");
                const long ln = data.line();
                const std::string ctx = e.name + " " + std::to_string(i) + ": ";
                auto fail = [&](const std::string& what) { where.Line(ln, ctx + what); };
                size_t t = 0;
                auto take = [&](PlyType type) -> double {
                    if (t >= tok.size()) fail("too few values on the line (header and data disagree)");
                    std::string_view s = tok[t++];
                    if (PlyIsInteger(type)) {
                        int64_t v;
                        if (!ParseInt(s, v)) fail(Quote(s) + " is not an integer");
                        return double(v);
                    }
                    double v;
                    if (!ParseDouble(s, v)) fail(Quote(s) + " is not a number");
                    return v;
                };
                values.assign(e.props.size(), 0.0);
                for (size_t k = 0; k < e.props.size(); ++k) {
                    const PlyProperty& p = e.props[k];
                    if (!p.list) {
                        values[k] = take(p.type);
                        continue;
                    }
                    double n = take(p.count_type);
                    if (n < 0) fail("negative list length " + Str(n));
                    if (n > double(tok.size() - t)) fail("list of " + Str(n) + " values but the line has fewer");
                    const bool wanted = is_face && int(k) == iface;
                    if (wanted) corners.clear();
                    for (int64_t j = 0; j < int64_t(n); ++j) {
                        double v = take(p.type);
                        if (wanted) corners.push_back(index(v, fail));
                    }
                    if (wanted) add_face(fail);
                }
                if (t != tok.size())
                    fail(std::to_string(tok.size() - t) + " more values than the header declares");
                if (is_vertex) add_vertex(values, fail);
            }
        }
        if (next_tokens())
            where.Line(data.line(), "data after the last element (header counts too small?)");
    } else {
        BinaryReader in(bytes, header_end, format == PlyFormat::BinaryBE, where);
        for (const PlyElement& e : elements) {
            const bool is_vertex = &e == vertex, is_face = &e == face;
            bool all_scalar = std::none_of(e.props.begin(), e.props.end(), [](const PlyProperty& p) { return p.list; });
            if (!is_vertex && all_scalar) {  // an element we don't read: skip it whole
                size_t per = 0;
                for (const PlyProperty& p : e.props) per += PlySize(p.type);
                if (per && e.count > in.left() / per) in.Need(in.left() + 1, e.name + " elements");
                in.Skip(per * e.count, e.name + " elements");
                continue;
            }
            for (uint64_t i = 0; i < e.count; ++i) {
                const size_t start = in.pos();
                const std::string ctx = e.name + " " + std::to_string(i);
                auto fail = [&](const std::string& what) { where.Byte(start, ctx + ": " + what); };
                values.assign(e.props.size(), 0.0);
                for (size_t k = 0; k < e.props.size(); ++k) {
                    const PlyProperty& p = e.props[k];
                    if (!p.list) {
                        values[k] = in.Value(p.type, ctx);
                        continue;
                    }
                    double n = in.Value(p.count_type, ctx);
                    if (n < 0) fail("negative list length " + Str(n));
                    const size_t item = PlySize(p.type);
                    if (n > double(in.left() / item)) in.Need(in.left() + 1, ctx);
                    const bool wanted = is_face && int(k) == iface;
                    if (!wanted) {
                        in.Skip(size_t(n) * item, ctx);
                        continue;
                    }
                    corners.clear();
                    for (int64_t j = 0; j < int64_t(n); ++j) corners.push_back(index(in.Value(p.type, ctx), fail));
                    add_face(fail);
                }
                if (is_vertex) add_vertex(values, fail);
            }
        }
        for (size_t p = in.pos(); p < bytes.size(); ++p)
            if (!std::isspace(static_cast<unsigned char>(bytes[p])))
                where.Byte(in.pos(), std::to_string(bytes.size() - in.pos()) +
                                         " bytes after the last element (header counts too small?)");
    }
    return b.Finish(where, normals);
}

// ---------------------------------------------------------------------------------------------
// STL: binary (84 + 50 n bytes) or ascii. Identical corners are merged into one vertex so that
// vertex normals can average over the adjacent facets [Eq 14-37].

struct VertexKey {
    uint32_t x, y, z;
    bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
    size_t operator()(const VertexKey& k) const {
        uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
        h ^= (k.y + 0x7F4A7C15ull + (h << 6) + (h >> 2)) * 0xBF58476D1CE4E5B9ull;
        h ^= (k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2));
        return size_t(h);
    }
};

class StlMerger {
public:
    StlMerger(Builder& b, size_t expected_vertices) : b_(b) { map_.reserve(expected_vertices); }
    // A facet's corners; a corner equal to an earlier one of the same facet gets its own vertex
    // (the facet is then a zero-area polygon, which is data: kept, not dropped).
    void Facet(const Vec3* p, size_t n) {
        corners_.clear();
        for (size_t k = 0; k < n; ++k) {
            Vec3 q = p[k] + Vec3(0.0f);  // -0 becomes +0
            VertexKey key{std::bit_cast<uint32_t>(q.x), std::bit_cast<uint32_t>(q.y), std::bit_cast<uint32_t>(q.z)};
            auto [it, inserted] = map_.emplace(key, uint32_t(b_.mesh.positions.size()));
            if (inserted) b_.mesh.positions.push_back(q);
            uint32_t id = it->second;
            if (std::find(corners_.begin(), corners_.end(), id) != corners_.end()) {
                id = uint32_t(b_.mesh.positions.size());
                b_.mesh.positions.push_back(q);
            }
            corners_.push_back(id);
        }
        b_.mesh.AddFace(corners_.data(), corners_.size());
    }

private:
    Builder& b_;
    std::unordered_map<VertexKey, uint32_t, VertexKeyHash> map_;
    std::vector<uint32_t> corners_;
};

Mesh ParseStlBinary(const std::string& bytes, uint32_t n, const Where& where) {
    if (n > kMaxElements) where.Byte(80, std::to_string(n) + " triangles is more than the limit of 50 million");
    Builder b;
    b.mesh.positions.reserve(size_t(n) / 2 + 3);
    b.mesh.indices.reserve(size_t(n) * 3);
    b.mesh.face_start.reserve(size_t(n) + 1);
    StlMerger merge(b, size_t(n) / 2 + 3);  // a closed triangle mesh has about n / 2 vertices
    BinaryReader in(bytes, 84, false, where);
    Vec3 p[3];
    for (uint32_t t = 0; t < n; ++t) {
        const size_t start = in.pos();
        in.Skip(12, "triangle " + std::to_string(t));  // facet normal: recomputed (Newell)
        for (Vec3& c : p)
            for (int k = 0; k < 3; ++k) {
                float v = in.Raw<float>();
                std::string problem = CoordinateProblem(v);
                if (!problem.empty()) where.Byte(start, "triangle " + std::to_string(t) + ": " + problem);
                c[k] = v;
            }
        in.Skip(2, "triangle " + std::to_string(t));  // attribute byte count
        merge.Facet(p, 3);
    }
    return b.Finish(where, false);
}

Mesh ParseStlAscii(const std::string& bytes, const Where& where) {
    Builder b;
    StlMerger merge(b, bytes.size() / 400);  // an ascii facet takes about 200 bytes
    LineReader reader(bytes, 0, 1, where);
    std::string_view line;
    std::vector<std::string_view> tok;
    std::vector<Vec3> loop;
    enum class State { Top, Solid, Facet, Loop, EndLoop } state = State::Top;
    bool any_solid = false;
    long facet_line = 0;
    while (reader.Next(line)) {
        Tokenize(line, tok, false);
        if (tok.empty()) continue;
        const long ln = reader.line();
        auto is = [&](const char* k) { return EqualsNoCase(tok[0], k); };
        auto unexpected = [&](const char* expected) {
            where.Line(ln, "expected " + std::string(expected) + ", found " + Quote(tok[0]));
        };
        switch (state) {
            case State::Top:
                if (!is("solid")) unexpected("'solid'");
                state = State::Solid;
                any_solid = true;
                break;
            case State::Solid:
                if (is("endsolid")) { state = State::Top; break; }
                if (!is("facet")) unexpected("'facet' or 'endsolid'");
                if (tok.size() != 5 || !EqualsNoCase(tok[1], "normal"))
                    where.Line(ln, "expected 'facet normal nx ny nz'");
                for (int k = 2; k < 5; ++k) {
                    double v;
                    if (!ParseDouble(tok[k], v)) where.Line(ln, Quote(tok[k]) + " is not a number");
                }
                facet_line = ln;
                state = State::Facet;
                break;
            case State::Facet:
                if (!is("outer") || tok.size() != 2 || !EqualsNoCase(tok[1], "loop")) unexpected("'outer loop'");
                loop.clear();
                state = State::Loop;
                break;
            case State::Loop:
                if (is("vertex")) {
                    if (tok.size() != 4) where.Line(ln, "vertex needs 3 coordinates, found " + std::to_string(tok.size() - 1));
                    double x = Coordinate(tok[1], where, ln), y = Coordinate(tok[2], where, ln),
                           z = Coordinate(tok[3], where, ln);
                    if (loop.size() >= 1000000) where.Line(ln, "facet with more than a million corners");
                    loop.emplace_back(float(x), float(y), float(z));
                    break;
                }
                if (!is("endloop")) unexpected("'vertex' or 'endloop'");
                if (loop.size() < 3)
                    where.Line(facet_line, "facet has " + std::to_string(loop.size()) + " corners (a face needs at least 3)");
                CheckCount(b.mesh.FaceCount() + 1, "facets", where, ln);
                merge.Facet(loop.data(), loop.size());
                state = State::EndLoop;
                break;
            case State::EndLoop:
                if (!is("endfacet")) unexpected("'endfacet'");
                state = State::Solid;
                break;
        }
    }
    if (!any_solid) where.Line(reader.line(), "no 'solid' in the file");
    if (state != State::Top)
        where.Line(reader.line(), "file ends inside a " + std::string(state == State::Solid ? "solid" : "facet") +
                                      " (truncated: no 'endsolid')");
    return b.Finish(where, false);
}

Mesh ParseStl(const std::string& bytes, const Where& where) {
    if (bytes.size() >= 84) {
        uint32_t n;
        std::memcpy(&n, bytes.data() + 80, 4);
        if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
        if (84 + 50 * uint64_t(n) == bytes.size()) return ParseStlBinary(bytes, n, where);
    }
    size_t first = bytes.find_first_not_of(" \t\r\n");
    // ASCII STL starts with "solid" and never holds a NUL byte; binary headers may say "solid" too.
    const bool solid = first != std::string::npos && bytes.size() - first >= 5 &&
                       EqualsNoCase(std::string_view(bytes).substr(first, 5), "solid");
    if (solid && (bytes.size() < 84 || bytes.find('\0') == std::string::npos)) return ParseStlAscii(bytes, where);
    if (bytes.size() >= 84) {
        uint32_t n;
        std::memcpy(&n, bytes.data() + 80, 4);
        where.Byte(80, "binary STL header says " + std::to_string(n) + " triangles (" +
                           std::to_string(84 + 50 * uint64_t(n)) + " bytes) but the file has " +
                           std::to_string(bytes.size()) + " bytes");
    }
    where.File("not an STL file (no 'solid' keyword, and too short for binary STL)");
}

// ---------------------------------------------------------------------------------------------
// Writers

// Shortest text that reads back as the same float.
void AppendFloat(std::string& out, float v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

template <class T>
void AppendLE(std::string& out, T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
    out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

std::string WriteObj(const Mesh& m) {
    std::string s = "# written by shadelab\n";
    const bool normals = m.normals.size() == m.positions.size() && !m.normals.empty();
    for (const Vec3& p : m.positions) {
        s += "v ";
        AppendFloat(s, p.x); s += ' ';
        AppendFloat(s, p.y); s += ' ';
        AppendFloat(s, p.z); s += '\n';
    }
    if (normals)
        for (const Vec3& n : m.normals) {
            s += "vn ";
            AppendFloat(s, n.x); s += ' ';
            AppendFloat(s, n.y); s += ' ';
            AppendFloat(s, n.z); s += '\n';
        }
    for (size_t f = 0; f < m.FaceCount(); ++f) {
        s += 'f';
        for (uint32_t k = 0; k < m.FaceSize(f); ++k) {
            std::string i = std::to_string(m.FaceBegin(f)[k] + 1);
            s += ' ';
            s += i;
            if (normals) { s += "//"; s += i; }
        }
        s += '\n';
    }
    return s;
}

std::string WriteOff(const Mesh& m) {
    std::string s = "OFF\n" + std::to_string(m.VertexCount()) + " " + std::to_string(m.FaceCount()) + " 0\n";
    for (const Vec3& p : m.positions) {
        AppendFloat(s, p.x); s += ' ';
        AppendFloat(s, p.y); s += ' ';
        AppendFloat(s, p.z); s += '\n';
    }
    for (size_t f = 0; f < m.FaceCount(); ++f) {
        s += std::to_string(m.FaceSize(f));
        for (uint32_t k = 0; k < m.FaceSize(f); ++k) { s += ' '; s += std::to_string(m.FaceBegin(f)[k]); }
        s += '\n';
    }
    return s;
}

std::string WritePly(const Mesh& m, bool ascii) {
    const bool normals = m.normals.size() == m.positions.size() && !m.normals.empty();
    uint32_t max_size = 0;
    for (size_t f = 0; f < m.FaceCount(); ++f) max_size = std::max(max_size, m.FaceSize(f));
    const bool uchar_count = max_size <= 255;
    std::string s = "ply\nformat ";
    s += ascii ? "ascii" : "binary_little_endian";
    s += " 1.0\ncomment written by shadelab\nelement vertex " + std::to_string(m.VertexCount()) +
         "\nproperty float x\nproperty float y\nproperty float z\n";
    if (normals) s += "property float nx\nproperty float ny\nproperty float nz\n";
    s += "element face " + std::to_string(m.FaceCount()) + "\nproperty list " +
         (uchar_count ? "uchar" : "int") + " int vertex_indices\nend_header\n";
    for (size_t v = 0; v < m.VertexCount(); ++v) {
        const Vec3& p = m.positions[v];
        if (ascii) {
            AppendFloat(s, p.x); s += ' ';
            AppendFloat(s, p.y); s += ' ';
            AppendFloat(s, p.z);
            if (normals) {
                const Vec3& n = m.normals[v];
                s += ' '; AppendFloat(s, n.x);
                s += ' '; AppendFloat(s, n.y);
                s += ' '; AppendFloat(s, n.z);
            }
            s += '\n';
        } else {
            for (int k = 0; k < 3; ++k) AppendLE<float>(s, p[k]);
            if (normals)
                for (int k = 0; k < 3; ++k) AppendLE<float>(s, m.normals[v][k]);
        }
    }
    for (size_t f = 0; f < m.FaceCount(); ++f) {
        const uint32_t n = m.FaceSize(f);
        if (ascii) {
            s += std::to_string(n);
            for (uint32_t k = 0; k < n; ++k) { s += ' '; s += std::to_string(m.FaceBegin(f)[k]); }
            s += '\n';
        } else {
            if (uchar_count) AppendLE<uint8_t>(s, uint8_t(n));
            else AppendLE<int32_t>(s, int32_t(n));
            for (uint32_t k = 0; k < n; ++k) AppendLE<int32_t>(s, int32_t(m.FaceBegin(f)[k]));
        }
    }
    return s;
}

// Binary STL: polygons fan-triangulated, facet normal = the polygon's Newell normal.
std::string WriteStl(const Mesh& m) {
    const size_t tris = m.TriangleCount();
    if (tris > 0xFFFFFFFFu) throw InputError("binary STL", "too many triangles");
    std::string s(80, ' ');
    std::memcpy(s.data(), "binary STL written by shadelab", 30);
    AppendLE<uint32_t>(s, uint32_t(tris));
    s.reserve(84 + 50 * tris);
    for (size_t f = 0; f < m.FaceCount(); ++f) {
        Vec3 n = NewellNormal(m, f);
        float len = glm::length(n);
        if (len > 0.0f && IsFinite(len)) n /= len;
        else n = Vec3(0.0f);
        const uint32_t* c = m.FaceBegin(f);
        for (uint32_t k = 1; k + 1 < m.FaceSize(f); ++k) {
            for (int i = 0; i < 3; ++i) AppendLE<float>(s, n[i]);
            for (uint32_t corner : {c[0], c[k], c[k + 1]})
                for (int i = 0; i < 3; ++i) AppendLE<float>(s, m.positions[corner][i]);
            AppendLE<uint16_t>(s, 0);
        }
    }
    return s;
}

// Newell normal ~ 0: the same test ComputeFaceNormals uses (relative to the squared perimeter).
bool IsDegenerate(const Mesh& m, size_t f) {
    DVec3 n(NewellNormal(m, f));
    const uint32_t* c = m.FaceBegin(f);
    uint32_t k = m.FaceSize(f);
    double scale = 0.0;
    for (uint32_t i = 0; i < k; ++i) {
        DVec3 d = DVec3(m.positions[c[(i + 1) % k]]) - DVec3(m.positions[c[i]]);
        scale += glm::dot(d, d);
    }
    double len = glm::length(n);
    return !(len > 1e-12 * scale) || !std::isfinite(len);
}

}  // namespace

MeshFormat MeshFormatFromPath(const std::string& path) {
    std::string ext;
    size_t dot = path.find_last_of('.');
    if (dot != std::string::npos && path.find('/', dot) == std::string::npos) ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == "obj") return MeshFormat::Obj;
    if (ext == "off") return MeshFormat::Off;
    if (ext == "ply") return MeshFormat::Ply;
    if (ext == "stl") return MeshFormat::Stl;
    throw InputError(path, "unknown mesh format (expected .obj, .off, .ply or .stl)");
}

bool LooksLikeMeshPath(const std::string& path) {
    try {
        MeshFormatFromPath(path);
        return true;
    } catch (const InputError&) {
        return false;
    }
}

Mesh ParseMesh(const std::string& bytes, MeshFormat format, const std::string& name_for_errors) {
    Where where{name_for_errors};
    if (bytes.empty()) where.File("empty file");
    switch (format) {
        case MeshFormat::Obj: return ParseObj(bytes, where);
        case MeshFormat::Off: return ParseOff(bytes, where);
        case MeshFormat::Ply: return ParsePly(bytes, where);
        case MeshFormat::Stl: return ParseStl(bytes, where);
    }
    where.File("unknown mesh format");
}

Mesh LoadMesh(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path, "no such file");
    if (fs::is_directory(path, ec)) throw InputError(path, "is a directory, not a file");
    const MeshFormat format = MeshFormatFromPath(path);
    if (fs::is_regular_file(path, ec)) {
        uintmax_t size = fs::file_size(path, ec);
        if (!ec && size > kMaxFileBytes)
            throw InputError(path, "file of " + std::to_string(size) + " bytes is larger than the 4 GiB limit");
    }
    return ParseMesh(ReadWholeFile(path), format, path);
}

void SaveMesh(const Mesh& mesh, const std::string& path, bool ascii_ply) {
    const MeshFormat format = MeshFormatFromPath(path);
    ValidateMesh(mesh, path);
    if (mesh.positions.empty()) throw InputError(path, "nothing to write: the mesh has no vertices");
    for (size_t v = 0; v < mesh.positions.size(); ++v)
        for (int k = 0; k < 3; ++k)
            if (std::fabs(mesh.positions[v][k]) > kMaxCoordinate)
                throw InputError(path, "vertex " + std::to_string(v) + ": coordinate " + Str(mesh.positions[v][k]) +
                                           " is too large to write (|value| > 1e15 would not load back)");
    std::string bytes;
    switch (format) {
        case MeshFormat::Obj: bytes = WriteObj(mesh); break;
        case MeshFormat::Off: bytes = WriteOff(mesh); break;
        case MeshFormat::Ply: bytes = WritePly(mesh, ascii_ply); break;
        case MeshFormat::Stl: bytes = WriteStl(mesh); break;
    }
    WriteFileAtomically(path, bytes);
}

MeshInfo AnalyzeMesh(const Mesh& mesh) {
    MeshInfo info;
    info.vertices = mesh.VertexCount();
    info.faces = mesh.FaceCount();
    info.triangles = mesh.TriangleCount();
    info.bounds = ComputeBounds(mesh);
    std::vector<bool> used(mesh.VertexCount(), false);
    std::vector<uint64_t> edges;  // undirected edge (lo << 32 | hi), once per polygon side
    edges.reserve(mesh.indices.size());
    for (size_t f = 0; f < mesh.FaceCount(); ++f) {
        const uint32_t n = mesh.FaceSize(f);
        const uint32_t* c = mesh.FaceBegin(f);
        ++info.polygon_sizes[n];
        if (IsDegenerate(mesh, f)) ++info.degenerate_faces;
        for (uint32_t k = 0; k < n; ++k) {
            used[c[k]] = true;
            uint64_t a = c[k], b = c[(k + 1) % n];
            edges.push_back(std::min(a, b) << 32 | std::max(a, b));
        }
    }
    std::sort(edges.begin(), edges.end());
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if (j - i == 1) ++info.boundary_edges;
        else if (j - i > 2) ++info.non_manifold_edges;
        i = j;
    }
    info.isolated_vertices = size_t(std::count(used.begin(), used.end(), false));
    // Duplicate vertices: same position as another vertex (counted beyond the first).
    std::vector<std::array<uint32_t, 3>> keys(mesh.VertexCount());
    for (size_t v = 0; v < mesh.VertexCount(); ++v) {
        Vec3 p = mesh.positions[v] + Vec3(0.0f);
        keys[v] = {std::bit_cast<uint32_t>(p.x), std::bit_cast<uint32_t>(p.y), std::bit_cast<uint32_t>(p.z)};
    }
    std::sort(keys.begin(), keys.end());
    for (size_t v = 1; v < keys.size(); ++v)
        if (keys[v] == keys[v - 1]) ++info.duplicate_vertices;
    info.closed = info.faces > 0 && info.boundary_edges == 0 && info.non_manifold_edges == 0;
    // Normals that differ from the Eq 14-37 ones came from the file (or a generator's analytic
    // normals); the Mesh does not record where its normals came from.
    if (!mesh.normals.empty()) {
        Mesh copy;
        copy.positions = mesh.positions;
        copy.indices = mesh.indices;
        copy.face_start = mesh.face_start;
        ComputeVertexNormals(copy, NormalWeighting::Unweighted);
        for (size_t v = 0; v < mesh.normals.size() && !info.has_file_normals; ++v)
            if (glm::length(copy.normals[v] - mesh.normals[v]) > 1e-5f) info.has_file_normals = true;
    }
    return info;
}

}  // namespace shadelab
