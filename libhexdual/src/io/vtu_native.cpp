// .vtu without an intermediate vtkUnstructuredGrid: the VTK XML layout that VTK itself writes
// in appended binary mode (version 0.1, end offsets, block-compressed arrays behind a size
// header), read and written straight from and into HexMesh arrays. The writer always uses LZ4
// blocks with UInt64 headers; the reader takes raw, LZ4 or zlib data with UInt32 or UInt64
// headers and numeric types of any width, and returns nothing for any other layout (ASCII,
// base64, other compressors), which VTK's own reader then handles.
#include "formats.hpp"

#include <vtkCellTypes.h>

#include <lz4.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string_view>

namespace hexdual::io::detail {

namespace {

using Bytes = hexdual::detail::Buffer<char>;

constexpr std::size_t block_size = std::size_t{1} << 20;
constexpr unsigned char vtk_quad = 9, vtk_hexahedron = 12, vtk_voxel = 11;

// ---- writing -------------------------------------------------------------------------------

class AppendedWriter {
public:
    explicit AppendedWriter(std::size_t expected_bytes) {
        out_.reserve(expected_bytes + expected_bytes / 200 + 4096); // LZ4's worst case is +0.4%
    }
    // Appends one array's bytes, LZ4-compressed in blocks; returns its offset.
    std::size_t add(const void* data, std::size_t bytes) {
        const std::size_t offset = out_.size();
        const std::size_t nblocks = (bytes + block_size - 1) / block_size;
        const std::size_t header_at = out_.size();
        std::vector<std::uint64_t> header(3 + nblocks);
        header[0] = nblocks;
        header[1] = block_size;
        header[2] = bytes % block_size;
        out_.resize(out_.size() + header.size() * 8);
        const auto* src = static_cast<const char*>(data);
        for (std::size_t b = 0; b < nblocks; ++b) {
            const std::size_t n = std::min(block_size, bytes - b * block_size);
            const std::size_t at = out_.size();
            out_.resize(at + static_cast<std::size_t>(LZ4_compressBound(static_cast<int>(n))));
            const int c =
                LZ4_compress_default(src + b * block_size, out_.data() + at, static_cast<int>(n),
                                     static_cast<int>(out_.size() - at));
            if (c <= 0)
                throw InputError("LZ4 compression failed");
            out_.resize(at + static_cast<std::size_t>(c));
            header[3 + b] = static_cast<std::uint64_t>(c);
        }
        std::memcpy(out_.data() + header_at, header.data(), header.size() * 8);
        return offset;
    }
    const Bytes& bytes() const { return out_; }

private:
    Bytes out_;
};

std::string joined_names(const std::map<std::int32_t, std::string>& names) {
    std::string r;
    for (const auto& [id, name] : names) {
        r += std::to_string(id) + ":" + name;
        r += '\0';
    }
    return r;
}

// ---- reading: a minimal scanner of the XML header ------------------------------------------

struct Tag {
    std::string name;
    std::map<std::string, std::string> attributes;
};

// The tags before <AppendedData>, in order, with their attributes (no nesting kept: the
// section a DataArray belongs to is the last section tag before it).
std::optional<std::vector<Tag>> scan_tags(const std::string& xml) {
    std::vector<Tag> tags;
    std::size_t pos = 0;
    while ((pos = xml.find('<', pos)) != std::string::npos) {
        const std::size_t end = xml.find('>', pos);
        if (end == std::string::npos)
            return std::nullopt;
        std::string body = xml.substr(pos + 1, end - pos - 1);
        pos = end + 1;
        if (body.empty() || body[0] == '/' || body[0] == '?' || body[0] == '!')
            continue;
        Tag t;
        std::size_t i = 0;
        while (i < body.size() && !std::isspace(static_cast<unsigned char>(body[i])) &&
               body[i] != '/')
            t.name += body[i++];
        while (i < body.size()) {
            while (i < body.size() &&
                   (std::isspace(static_cast<unsigned char>(body[i])) || body[i] == '/'))
                ++i;
            std::string key;
            while (i < body.size() && body[i] != '=' &&
                   !std::isspace(static_cast<unsigned char>(body[i])))
                key += body[i++];
            if (i >= body.size() || body[i] != '=')
                break;
            ++i;
            if (i >= body.size() || body[i] != '"')
                return std::nullopt;
            const std::size_t close = body.find('"', i + 1);
            if (close == std::string::npos)
                return std::nullopt;
            t.attributes[key] = body.substr(i + 1, close - i - 1);
            i = close + 1;
        }
        tags.push_back(std::move(t));
        if (tags.back().name == "AppendedData")
            break;
    }
    return tags;
}

struct ArrayRef {
    std::string section, type, name;
    std::size_t offset = 0, components = 1;
    std::string tuples; // NumberOfTuples, as written (string arrays need it)
};

std::size_t type_size(const std::string& type) {
    if (type == "Int8" || type == "UInt8")
        return 1;
    if (type == "Int16" || type == "UInt16")
        return 2;
    if (type == "Int32" || type == "UInt32" || type == "Float32")
        return 4;
    if (type == "Int64" || type == "UInt64" || type == "Float64")
        return 8;
    return 0;
}

// All values of an integer array as int64 (one switch on the type, then a plain loop).
std::vector<long long> as_integers(const Bytes& bytes, const std::string& type) {
    const std::size_t w = type_size(type);
    std::vector<long long> r(w ? bytes.size() / w : 0);
    auto convert = [&](auto v) {
        for (std::size_t i = 0; i < r.size(); ++i) {
            std::memcpy(&v, bytes.data() + i * sizeof(v), sizeof(v));
            r[i] = static_cast<long long>(v);
        }
    };
    if (type == "Int8")
        convert(std::int8_t{});
    else if (type == "UInt8")
        convert(std::uint8_t{});
    else if (type == "Int16")
        convert(std::int16_t{});
    else if (type == "UInt16")
        convert(std::uint16_t{});
    else if (type == "Int32")
        convert(std::int32_t{});
    else if (type == "UInt32")
        convert(std::uint32_t{});
    else if (type == "Int64")
        convert(std::int64_t{});
    else if (type == "UInt64")
        convert(std::uint64_t{});
    else if (type == "Float32")
        convert(float{});
    else
        convert(double{});
    return r;
}

class AppendedReader {
public:
    AppendedReader(const Bytes& file_bytes, std::size_t base, bool header64, std::string compressor,
                   bool big_endian = false)
        : data_(file_bytes), base_(base), header64_(header64), big_endian_(big_endian),
          compressor_(std::move(compressor)) {}

    // Decodes the array at `offset` straight into `dst`, which must take exactly `bytes`.
    void decode_into(std::size_t offset, void* dst, std::size_t bytes) const {
        const Bytes b = decode(offset, dst, bytes);
        if (!b.empty() && b.size() != bytes)
            throw InputError("an array holds " + std::to_string(b.size()) + " bytes, not the " +
                             std::to_string(bytes) + " its declaration implies");
        if (!b.empty())
            std::memcpy(dst, b.data(), bytes);
    }

    // The decoded bytes of the array at `offset`. With `dst`, compressed data whose decoded
    // size is exactly `dst_bytes` goes there instead, and an empty buffer is returned.
    Bytes decode(std::size_t offset, void* dst = nullptr, std::size_t dst_bytes = 0) const {
        std::size_t at = start(offset);
        if (compressor_.empty()) {
            const std::uint64_t n = header(at);
            need(at, n);
            return Bytes(data_.begin() + static_cast<std::ptrdiff_t>(at),
                         data_.begin() + static_cast<std::ptrdiff_t>(at + n));
        }
        const std::uint64_t nblocks = header(at), bsize = header(at), last = header(at);
        if (nblocks > data_.size() || bsize == 0 || bsize > (std::uint64_t{1} << 31) ||
            last > bsize)
            throw InputError("corrupt compressed array header in the appended data");
        std::vector<std::uint64_t> csize(nblocks);
        for (auto& c : csize)
            c = header(at);
        const std::uint64_t total =
            nblocks == 0 ? 0 : (nblocks - 1) * bsize + (last ? last : bsize);
        if (total > 16 * data_.size() + (std::uint64_t{1} << 20) * 16)
            throw InputError("a compressed array claims more data than the file can hold");
        const bool direct = dst && dst_bytes == total && total > 0;
        Bytes out(direct ? 0 : total);
        char* target = direct ? static_cast<char*>(dst) : out.data();
        std::size_t put = 0;
        for (std::uint64_t b = 0; b < nblocks; ++b) {
            const std::uint64_t n = b + 1 == nblocks ? total - put : bsize;
            need(at, csize[b]);
            if (!inflate(data_.data() + at, csize[b], target + put, n))
                throw InputError("a compressed block of the appended data does not decompress");
            at += csize[b];
            put += n;
        }
        return out;
    }

    // The decoded size of the array at `offset`, from its header alone.
    std::uint64_t decoded_size(std::size_t offset) const {
        std::size_t at = start(offset);
        if (compressor_.empty())
            return header(at);
        std::vector<std::uint64_t> csize;
        return compressed_layout(at, csize);
    }

private:
    const Bytes& data_;
    std::size_t base_;

    std::size_t start(std::size_t offset) const {
        if (offset > data_.size() - base_)
            throw InputError("an array's offset points past the end of the file");
        return base_ + offset;
    }
    // Reads a compressed array's header at `at` (advancing it past the header): block sizes
    // into `csize`, and returns the decoded size. No valid LZ4 or zlib stream expands more than
    // 255 or 1032 times, so a header claiming more is corrupt, whatever it says.
    std::uint64_t compressed_layout(std::size_t& at, std::vector<std::uint64_t>& csize) const {
        const std::uint64_t nblocks = header(at), bsize = header(at), last = header(at);
        const std::uint64_t w = header64_ ? 8 : 4;
        if (nblocks > (data_.size() - at) / w || bsize == 0 || bsize > (std::uint64_t{1} << 31) ||
            last > bsize)
            throw InputError("corrupt compressed array header in the appended data");
        csize.resize(nblocks);
        std::uint64_t compressed = 0;
        for (auto& c : csize) {
            c = header(at);
            if (c > data_.size())
                throw InputError("a compressed block is larger than the file");
            compressed += c;
        }
        const std::uint64_t total =
            nblocks == 0 ? 0 : (nblocks - 1) * bsize + (last ? last : bsize);
        if (total > 1100 * compressed + 64)
            throw InputError("a compressed array claims more data than its blocks can hold");
        return total;
    }
    bool header64_;
    bool big_endian_; // the file's byte order, for the headers of files VTK reads
    std::string compressor_;

    void need(std::size_t at, std::uint64_t n) const {
        if (at > data_.size() || n > data_.size() - at)
            throw InputError("the appended data ends early (truncated file?)");
    }
    std::uint64_t header(std::size_t& at) const {
        const std::size_t w = header64_ ? 8 : 4;
        need(at, w);
        std::uint64_t v = 0;
        for (std::size_t k = 0; k < w; ++k) {
            const auto byte = static_cast<std::uint64_t>(static_cast<unsigned char>(data_[at + k]));
            v |= byte << (8 * (big_endian_ ? w - 1 - k : k));
        }
        at += w;
        return v;
    }
    bool inflate(const char* src, std::uint64_t n, char* dst, std::uint64_t m) const {
        if (n > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ||
            m > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
            return false;
        if (compressor_ == "vtkLZ4DataCompressor")
            return LZ4_decompress_safe(src, dst, static_cast<int>(n), static_cast<int>(m)) ==
                   static_cast<int>(m);
        uLongf got = static_cast<uLongf>(m);
        return uncompress(reinterpret_cast<Bytef*>(dst), &got, reinterpret_cast<const Bytef*>(src),
                          static_cast<uLong>(n)) == Z_OK &&
               got == m;
    }
};

void read_names(const Bytes& raw, std::map<std::int32_t, std::string>& out) {
    const std::string bytes(raw.begin(), raw.end());
    std::size_t start = 0;
    while (start < bytes.size()) {
        std::size_t end = bytes.find('\0', start);
        if (end == std::string::npos)
            end = bytes.size();
        const std::string v = bytes.substr(start, end - start);
        if (const auto colon = v.find(':'); colon != std::string::npos) {
            try {
                out[std::stoi(v.substr(0, colon))] = v.substr(colon + 1);
            } catch (const std::exception&) {
            }
        }
        start = end + 1;
    }
}

std::size_t to_size(const std::string& s) {
    try {
        const long long v = std::stoll(s);
        return v < 0 ? std::numeric_limits<std::size_t>::max() : static_cast<std::size_t>(v);
    } catch (const std::exception&) {
        return std::numeric_limits<std::size_t>::max();
    }
}

} // namespace

void write_vtu_native(const HexMesh& mesh, const std::filesystem::path& file) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Hex) == 8 * sizeof(Index));
    const std::size_t nh = mesh.hexes.size(), nq = mesh.surface_quads.size(), nc = nh + nq;
    AppendedWriter app(mesh.points.size() * sizeof(Vec3) + nh * 41 + nq * 25);
    const std::string block_names = joined_names(mesh.block_names);
    const std::string surface_names = joined_names(mesh.surface_names);
    const std::size_t off_bnames = app.add(block_names.data(), block_names.size());
    const std::size_t off_snames = app.add(surface_names.data(), surface_names.size());
    std::vector<std::int32_t> ints(nc);
    for (std::size_t c = 0; c < nh; ++c)
        ints[c] = mesh.block[c];
    for (std::size_t q = 0; q < nq; ++q)
        ints[nh + q] = mesh.surface_quads[q].surface;
    const std::size_t off_entity = app.add(ints.data(), nc * 4);
    const std::size_t off_points = app.add(mesh.points.data(), mesh.points.size() * sizeof(Vec3));
    std::size_t off_conn;
    if (nq == 0) {
        off_conn = app.add(mesh.hexes.data(), nh * sizeof(Hex)); // already the connectivity
    } else {
        std::vector<Index> conn(8 * nh + 4 * nq);
        std::memcpy(conn.data(), mesh.hexes.data(), nh * sizeof(Hex));
        for (std::size_t q = 0; q < nq; ++q)
            std::memcpy(conn.data() + 8 * nh + 4 * q, mesh.surface_quads[q].nodes.data(), 16);
        off_conn = app.add(conn.data(), conn.size() * 4);
    }
    if (8 * nh + 4 * nq > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw InputError("the mesh is too large for 32-bit .vtu offsets");
    for (std::size_t c = 0; c < nh; ++c)
        ints[c] = static_cast<std::int32_t>(8 * (c + 1));
    for (std::size_t q = 0; q < nq; ++q)
        ints[nh + q] = static_cast<std::int32_t>(8 * nh + 4 * (q + 1));
    const std::size_t off_offsets = app.add(ints.data(), nc * 4);
    std::vector<unsigned char> types(nc, vtk_hexahedron);
    std::fill(types.begin() + static_cast<std::ptrdiff_t>(nh), types.end(), vtk_quad);
    const std::size_t off_types = app.add(types.data(), nc);

    auto array = [](const char* type, const char* name, std::size_t offset, int comps = 1) {
        std::string s = std::string("<DataArray type=\"") + type + "\" Name=\"" + name + "\"";
        if (comps != 1)
            s += " NumberOfComponents=\"" + std::to_string(comps) + "\"";
        return s + " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
    };
    std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
                      "byte_order=\"LittleEndian\" header_type=\"UInt64\" "
                      "compressor=\"vtkLZ4DataCompressor\">\n<UnstructuredGrid>\n<FieldData>\n";
    xml += "<Array type=\"String\" Name=\"BlockNames\" NumberOfTuples=\"" +
           std::to_string(mesh.block_names.size()) + "\" format=\"appended\" offset=\"" +
           std::to_string(off_bnames) + "\"/>\n";
    xml += "<Array type=\"String\" Name=\"SurfaceNames\" NumberOfTuples=\"" +
           std::to_string(mesh.surface_names.size()) + "\" format=\"appended\" offset=\"" +
           std::to_string(off_snames) + "\"/>\n";
    xml += "</FieldData>\n<Piece NumberOfPoints=\"" + std::to_string(mesh.points.size()) +
           "\" NumberOfCells=\"" + std::to_string(nc) + "\">\n<PointData>\n</PointData>\n";
    xml += "<CellData Scalars=\"CellEntityIds\">\n" + array("Int32", "CellEntityIds", off_entity) +
           "</CellData>\n<Points>\n" + array("Float64", "Points", off_points, 3) +
           "</Points>\n<Cells>\n" + array("Int32", "connectivity", off_conn) +
           array("Int32", "offsets", off_offsets) + array("UInt8", "types", off_types) +
           "</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
    std::ofstream out(file, std::ios::binary);
    out.write(xml.data(), static_cast<std::streamsize>(xml.size()));
    out.write(app.bytes().data(), static_cast<std::streamsize>(app.bytes().size()));
    const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
    out.write(tail.data(), static_cast<std::streamsize>(tail.size()));
    out.close();
    if (!out)
        throw InputError("cannot write " + file.string() + " (disk full?)");
}

namespace {

// The first bytes of a base64 text (at most out.size(), whole groups of 4 characters).
std::size_t base64_prefix(std::string_view text, std::span<unsigned char> out) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z')
            return c - 'A';
        if (c >= 'a' && c <= 'z')
            return c - 'a' + 26;
        if (c >= '0' && c <= '9')
            return c - '0' + 52;
        return c == '+' ? 62 : c == '/' ? 63 : -1;
    };
    std::size_t n = 0;
    for (std::size_t i = 0; i + 4 <= text.size() && n + 3 <= out.size(); i += 4) {
        int v[4];
        for (int k = 0; k < 4; ++k)
            v[k] = value(text[i + k]);
        if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[3] < 0)
            break;
        const unsigned bits = (v[0] << 18) | (v[1] << 12) | (v[2] << 6) | v[3];
        out[n++] = static_cast<unsigned char>(bits >> 16);
        out[n++] = static_cast<unsigned char>(bits >> 8);
        out[n++] = static_cast<unsigned char>(bits);
    }
    return n;
}

// The compression header at the start of a base64 text (an inline array, or one in base64
// appended data): number of blocks, block size, last block size, then each block's compressed
// size. It must describe blocks that the text can hold, and, where VTK will read values from the
// array (`needed`), at least one block: VTK reads block 0 of an array without blocks.
void check_base64_header(std::string_view text, std::size_t word, bool big_endian,
                         std::size_t file_size, const std::string& name, bool needed) {
    const std::size_t start = text.find_first_not_of(" \t\r\n");
    if (start == std::string_view::npos)
        return;
    text = text.substr(start);
    std::vector<unsigned char> bytes(3 * word);
    if (base64_prefix(text, bytes) < 3 * word) {
        // Not base64 from here on (an offset into the middle of another array's text, say):
        // VTK decodes it anyway and trusts the result.
        if (needed)
            throw InputError("the compression header of the array '" + name +
                             "' is not base64 where the array starts; the file is damaged");
        return;
    }
    auto at_word = [&](std::size_t k) {
        std::uint64_t v = 0;
        for (std::size_t b = 0; b < word; ++b)
            v |= static_cast<std::uint64_t>(bytes[k * word + b])
                 << (8 * (big_endian ? word - 1 - b : b));
        return v;
    };
    const std::uint64_t blocks = at_word(0), size = at_word(1), last = at_word(2);
    // The header alone is (3 + blocks) words, 4 base64 characters for every 3 bytes.
    const std::uint64_t header_chars = ((3 + blocks) * word + 2) / 3 * 4;
    const std::uint64_t most = 1100 * static_cast<std::uint64_t>(file_size) + (1u << 16);
    auto refuse = [&](const std::string& what) {
        throw InputError("the compression header of the array '" + name + "' " + what +
                         "; the file is damaged");
    };
    if (blocks > text.size() || header_chars > text.size() || size > most || last > most)
        refuse("claims " + std::to_string(blocks) + " blocks of " + std::to_string(size) +
               " bytes, more than the file holds");
    if (blocks == 0 && needed)
        refuse("has no blocks, but the piece needs values from it");
    bytes.assign(((3 + blocks) * word + 2) / 3 * 3, 0); // whole groups of 3 bytes
    if (base64_prefix(text, bytes) < (3 + blocks) * word)
        return; // the header is cut short: VTK's parser reads nothing more
    // Each block's compressed bytes, within what the array's text holds.
    std::uint64_t compressed = 0;
    for (std::uint64_t k = 0; k < blocks; ++k) {
        compressed += at_word(3 + k);
        if (compressed > text.size())
            refuse("claims compressed blocks longer than the array's text");
    }
}

// VTK's parser reads the compression header of a base64 array -- number of blocks, block
// size, last block size, then one compressed size per block -- and allocates what it says
// before reading on: a damaged one asked for 16 GB. So every inline binary array's header, and
// every header in base64 appended data, is checked first.
void check_base64_headers(std::string_view xml, std::size_t file_size) {
    const std::size_t appended = xml.find("<AppendedData");
    const std::string_view head = xml.substr(0, appended);
    const std::size_t file_tag = head.find("<VTKFile");
    if (file_tag == std::string_view::npos)
        return;
    const std::string_view vtkfile = head.substr(file_tag, head.find('>', file_tag) - file_tag);
    if (vtkfile.find("compressor=") == std::string_view::npos)
        return; // uncompressed data: its one-word header sizes nothing
    const std::size_t word =
        vtkfile.find("header_type=\"UInt64\"") != std::string_view::npos ? 8 : 4;
    const bool big_endian = vtkfile.find("byte_order=\"BigEndian\"") != std::string_view::npos;
    // The base64 appended data, when there is some: after the '_' that follows the tag.
    std::string_view encoded;
    if (appended != std::string_view::npos) {
        const std::size_t tag_end = xml.find('>', appended);
        const std::string_view tag = xml.substr(appended, tag_end - appended);
        if (tag_end != std::string_view::npos &&
            tag.find("encoding=\"base64\"") != std::string_view::npos) {
            const std::size_t mark = xml.find('_', tag_end);
            if (mark != std::string_view::npos)
                encoded = xml.substr(mark + 1);
        }
    }
    // A <DataArray> lies in a piece; VTK reads values from it when the piece has any points
    // or cells (field data, the <Array>s, may be empty).
    const std::size_t piece = head.find("<Piece");
    const std::string_view piece_tag =
        piece == std::string_view::npos ? std::string_view() : head.substr(piece, 200);
    const bool pieces_have_values =
        piece_tag.find("NumberOfPoints=\"0\"") == std::string_view::npos ||
        piece_tag.find("NumberOfCells=\"0\"") == std::string_view::npos;
    for (std::size_t at = head.find("<DataArray"); at != std::string_view::npos;
         at = head.find("<DataArray", at + 1)) {
        const std::size_t close = head.find('>', at);
        if (close == std::string_view::npos)
            return; // malformed tags were refused before this
        const std::string_view tag = head.substr(at, close - at);
        const auto attribute = [&](std::string_view key) {
            const std::size_t k = tag.find(key);
            if (k == std::string_view::npos)
                return std::string();
            const std::size_t v = k + key.size();
            return std::string(tag.substr(v, tag.find('"', v) - v));
        };
        const std::string name = attribute("Name=\"");
        if (tag.find("format=\"binary\"") != std::string_view::npos && tag.back() != '/') {
            std::string_view text = head.substr(close + 1);
            check_base64_header(text.substr(0, text.find('<')), word, big_endian, file_size, name,
                                pieces_have_values);
        } else if (tag.find("format=\"appended\"") != std::string_view::npos && !encoded.empty()) {
            const std::size_t offset = to_size(attribute("offset=\""));
            if (offset < encoded.size())
                check_base64_header(encoded.substr(offset), word, big_endian, file_size, name,
                                    pieces_have_values);
        }
    }
}

// What VTK's XML reader needs to find in the tags without crashing (fuzzing showed it
// dereferencing a missing type, for one): InputError naming the first thing that is off.
void check_structure_for_vtk(const std::string_view xml, std::size_t file_size) {
    const std::size_t end = xml.find("<AppendedData");
    const auto tags = scan_tags(
        std::string(xml.substr(0, end == std::string_view::npos ? xml.size() : end + 64)));
    if (!tags)
        throw InputError("the XML is malformed (an unterminated tag or attribute)");
    static const std::set<std::string> types = {"Int8",   "UInt8", "Int16",  "UInt16",  "Int32",
                                                "UInt32", "Int64", "UInt64", "Float32", "Float64",
                                                "String", "Bit",   "IdType"};
    static const std::set<std::string> formats = {"ascii", "binary", "appended"};
    static const std::set<std::string> compressors = {
        "", "vtkZLibDataCompressor", "vtkLZ4DataCompressor", "vtkLZMADataCompressor"};
    auto get = [](const Tag& t, const char* k) {
        auto it = t.attributes.find(k);
        return it == t.attributes.end() ? std::optional<std::string>() : it->second;
    };
    auto count = [&](const Tag& t, const char* k, std::size_t most) {
        const auto v = get(t, k);
        if (!v || v->empty() || v->size() > 19 ||
            v->find_first_not_of("0123456789") != std::string::npos || std::stoull(*v) > most)
            throw InputError("<" + t.name + "> has " + k + "=\"" + v.value_or("") +
                             "\", which is not a count this file can hold");
    };
    // What a .vtu holds; VTK's reader dereferenced the array it did not make of an unknown
    // element inside <FieldData>.
    static const std::set<std::string> elements = {
        "VTKFile",      "UnstructuredGrid", "FieldData", "Piece",     "PointData",
        "CellData",     "Points",           "Cells",     "DataArray", "Array",
        "AppendedData", "InformationKey",   "Value"};
    int files = 0, pieces = 0;
    for (const Tag& t : *tags) {
        if (!elements.count(t.name))
            throw InputError("the file holds an element <" + t.name.substr(0, 40) +
                             ">, which a VTK unstructured grid does not have");
        if (t.name == "VTKFile") {
            ++files;
            if (get(t, "type") != std::optional<std::string>("UnstructuredGrid"))
                throw InputError("<VTKFile> is not of type \"UnstructuredGrid\"");
            if (const auto c = get(t, "compressor"); c && !compressors.count(*c))
                throw InputError("<VTKFile> names an unknown compressor \"" + *c + "\"");
            if (const auto h = get(t, "header_type"); h && *h != "UInt32" && *h != "UInt64")
                throw InputError("<VTKFile> has header_type \"" + *h + "\"");
            if (const auto b = get(t, "byte_order"); b && *b != "LittleEndian" && *b != "BigEndian")
                throw InputError("<VTKFile> has byte_order \"" + *b + "\"");
            // Without it VTK guesses the order of binary headers, and trusts what it decodes.
            if (!get(t, "byte_order") &&
                (xml.find("format=\"binary\"") != std::string_view::npos ||
                 xml.find("format=\"appended\"") != std::string_view::npos))
                throw InputError("<VTKFile> has no byte_order, which its binary data needs");
        } else if (t.name == "Piece") {
            ++pieces;
            count(t, "NumberOfPoints", 64 * file_size);
            count(t, "NumberOfCells", 64 * file_size);
        } else if (t.name == "DataArray" || t.name == "Array") {
            const auto type = get(t, "type");
            if (!type || !types.count(*type))
                throw InputError("<" + t.name + " Name=\"" + get(t, "Name").value_or("") +
                                 "\"> has no known type");
            if (const auto f = get(t, "format"); f && !formats.count(*f))
                throw InputError("<" + t.name + " Name=\"" + get(t, "Name").value_or("") +
                                 "\"> has an unknown format \"" + *f + "\"");
            if (get(t, "NumberOfComponents"))
                count(t, "NumberOfComponents", 1024);
            if (get(t, "NumberOfTuples"))
                count(t, "NumberOfTuples", 64 * file_size);
            if (get(t, "offset"))
                count(t, "offset", file_size);
        } else if (t.name == "AppendedData") {
            // VTK reads any other encoding as raw, whose headers hexdual has not checked.
            if (const auto e = get(t, "encoding"); e && *e != "raw" && *e != "base64")
                throw InputError("<AppendedData> has an unknown encoding \"" + e->substr(0, 20) +
                                 "\"");
        }
    }
    if (files != 1 || pieces < 1)
        throw InputError("the file does not hold one <VTKFile> with a <Piece>");
    check_base64_headers(xml, file_size);
}

} // namespace

std::optional<HexMesh> read_vtu_native(const std::filesystem::path& file, ReadReport& report) {
    std::ifstream in(file, std::ios::binary);
    Bytes bytes(static_cast<std::size_t>(std::filesystem::file_size(file)));
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (static_cast<std::size_t>(in.gcount()) != bytes.size())
        throw InputError("the file could not be read in full");
    // The XML header ends at <AppendedData ...>; binary data follows it.
    const std::string_view view(bytes.data(), bytes.size());
    const std::size_t appended = view.find("<AppendedData");
    if (appended == std::string_view::npos) {
        check_structure_for_vtk(view, bytes.size()); // VTK's reader takes it from here
        return std::nullopt;
    }
    const auto tags = scan_tags(std::string(view.substr(0, appended + 64)));
    if (!tags || tags->empty()) {
        check_structure_for_vtk(view, bytes.size());
        return std::nullopt;
    }
    const Tag* vtkfile = nullptr;
    const Tag* piece = nullptr;
    std::vector<ArrayRef> arrays;
    std::string section;
    int pieces = 0;
    bool not_ours = false; // a layout this reader does not take: VTK's reader will
    for (const Tag& t : *tags) {
        if (t.name == "VTKFile")
            vtkfile = &t;
        else if (t.name == "Piece")
            piece = &t, ++pieces;
        else if (t.name == "Points" || t.name == "Cells" || t.name == "CellData" ||
                 t.name == "PointData" || t.name == "FieldData")
            section = t.name;
        else if (t.name == "DataArray" || t.name == "Array") {
            auto get = [&](const char* k) {
                auto it = t.attributes.find(k);
                return it == t.attributes.end() ? std::string() : it->second;
            };
            // An array that is not (declared) appended is VTK's to read; one with an offset
            // is still checked below, as VTK may read it from the appended data after all.
            if (get("format") != "appended") {
                not_ours = true;
                if (get("offset").empty())
                    continue;
            }
            const std::string comps = get("NumberOfComponents");
            arrays.push_back({section, get("type"), get("Name"), to_size(get("offset")),
                              comps.empty() ? 1 : to_size(comps), get("NumberOfTuples")});
        } else if (t.name == "AppendedData") {
            if (t.attributes.count("encoding") && t.attributes.at("encoding") != "raw") {
                check_structure_for_vtk(view, bytes.size());
                return std::nullopt; // base64: VTK decodes it
            }
        }
    }
    // Before VTK's reader gets a file this reader does not take, every array header it can
    // check is checked: VTK trusts them, and allocates whatever a corrupt one claims.
    auto attr = [](const Tag* t, const char* k) {
        if (!t)
            return std::string();
        auto it = t->attributes.find(k);
        return it == t->attributes.end() ? std::string() : it->second;
    };
    auto fallback = [&]() -> std::optional<HexMesh> {
        check_structure_for_vtk(view, bytes.size());
        const std::string comp = attr(vtkfile, "compressor"), ht = attr(vtkfile, "header_type");
        const std::size_t mark = view.find('_', appended);
        if ((comp.empty() || comp == "vtkLZ4DataCompressor" || comp == "vtkZLibDataCompressor") &&
            (ht.empty() || ht == "UInt32" || ht == "UInt64") && mark != std::string_view::npos) {
            const AppendedReader check(bytes, mark + 1, ht == "UInt64", comp,
                                       attr(vtkfile, "byte_order") == "BigEndian");
            const bool has_points = to_size(attr(piece, "NumberOfPoints")) > 0;
            const bool has_cells = to_size(attr(piece, "NumberOfCells")) > 0;
            for (const auto& a : arrays) {
                const std::uint64_t size = check.decoded_size(a.offset);
                if (size > 64 * bytes.size() + (std::uint64_t{1} << 24))
                    throw InputError("the appended array '" + a.name +
                                     "' claims more data than the file can hold");
                // VTK's parser reads block 0 of a compressed array with no blocks (a null
                // dereference) when the piece needs values from it.
                const bool needed =
                    ((a.section == "Points" || a.section == "PointData") && has_points) ||
                    ((a.section == "Cells" || a.section == "CellData") && has_cells);
                if (size == 0 && needed && !comp.empty())
                    throw InputError("the appended array '" + a.name + "' holds no data, but the " +
                                     "piece has " + (has_cells ? "cells" : "points") +
                                     " that need it");
                // VTK's reader writes past a string array that holds more strings (each ended
                // by a 0 byte) than its NumberOfTuples.
                if (a.type == "String" && size > 0) {
                    const Bytes data = check.decode(a.offset);
                    const auto strings =
                        static_cast<std::size_t>(std::count(data.begin(), data.end(), '\0'));
                    if (to_size(a.tuples.empty() ? "1" : a.tuples) < strings + (data.back() != 0))
                        throw InputError("the string array '" + a.name + "' holds " +
                                         std::to_string(strings) + " strings, more than its " +
                                         "NumberOfTuples (" + a.tuples + ")");
                }
            }
        }
        return std::nullopt;
    };
    if (!vtkfile || !piece || pieces != 1 || not_ours)
        return fallback();
    const std::string compressor = attr(vtkfile, "compressor");
    if (attr(vtkfile, "type") != "UnstructuredGrid" ||
        attr(vtkfile, "byte_order") != "LittleEndian" ||
        (attr(vtkfile, "version") != "0.1" && attr(vtkfile, "version") != "1.0") ||
        (!compressor.empty() && compressor != "vtkLZ4DataCompressor" &&
         compressor != "vtkZLibDataCompressor"))
        return fallback();
    const std::string header_type = attr(vtkfile, "header_type");
    if (!header_type.empty() && header_type != "UInt32" && header_type != "UInt64")
        return fallback();
    const std::size_t underscore = view.find('_', appended);
    if (underscore == std::string_view::npos)
        throw InputError("the appended data section has no '_' marker (truncated file?)");
    const AppendedReader reader(bytes, underscore + 1, header_type == "UInt64", compressor);

    auto find = [&](const char* sec, const char* name) -> const ArrayRef* {
        for (const auto& a : arrays)
            if (a.section == sec && a.name == name)
                return &a;
        return nullptr;
    };
    const ArrayRef* pts = nullptr;
    for (const auto& a : arrays)
        if (a.section == "Points")
            pts = &a;
    const ArrayRef* conn = find("Cells", "connectivity");
    const ArrayRef* offs = find("Cells", "offsets");
    const ArrayRef* types = find("Cells", "types");
    if (!pts || !conn || !offs || !types || pts->components != 3 || types->type != "UInt8" ||
        (pts->type != "Float64" && pts->type != "Float32") || type_size(conn->type) == 0 ||
        type_size(offs->type) == 0 || pts->type.empty())
        return fallback();
    const std::size_t np = to_size(attr(piece, "NumberOfPoints"));
    const std::size_t nc = to_size(attr(piece, "NumberOfCells"));
    if (np > bytes.size() * 64 || nc > bytes.size() * 64)
        throw InputError("the piece declares more points or cells than the file can hold");

    HexMesh mesh;
    {
        if (reader.decoded_size(pts->offset) != np * 3 * type_size(pts->type))
            throw InputError("the Points array does not hold the " + std::to_string(np) +
                             " points the piece declares");
        mesh.points.resize(np);
        if (pts->type == "Float64") {
            reader.decode_into(pts->offset, mesh.points.data(), np * sizeof(Vec3));
        } else {
            const Bytes p = reader.decode(pts->offset); // size checked above
            for (std::size_t i = 0; i < np; ++i) {
                float xyz[3];
                std::memcpy(xyz, p.data() + 12 * i, 12);
                mesh.points[i] = {xyz[0], xyz[1], xyz[2]};
            }
        }
    }
    const Bytes t = reader.decode(types->offset);
    const Bytes o = reader.decode(offs->offset);
    const std::size_t cw = type_size(conn->type), ow = type_size(offs->type);
    if (t.size() != nc || o.size() != nc * ow)
        throw InputError("the cell arrays do not hold the " + std::to_string(nc) +
                         " cells declared");
    // nh hexes followed by nq quads with 32-bit arrays (what hexdual writes, and what VTK
    // writes for such a mesh) decode straight into the hex array, sized to hold the quads'
    // tail too; the quads are then moved out and the array shrunk.
    std::size_t nh = 0;
    while (nh < nc && static_cast<unsigned char>(t[nh]) == vtk_hexahedron)
        ++nh;
    const std::size_t nq = nc - nh;
    bool bulk = conn->type == "Int32" && offs->type == "Int32" &&
                reader.decoded_size(conn->offset) == 32 * nh + 16 * nq;
    for (std::size_t k = 0; k < nc && bulk; ++k) {
        std::int32_t end;
        std::memcpy(&end, o.data() + 4 * k, 4);
        bulk = (k < nh || static_cast<unsigned char>(t[k]) == vtk_quad) &&
               end == static_cast<std::int32_t>(k < nh ? 8 * (k + 1) : 8 * nh + 4 * (k + 1 - nh));
    }
    Bytes c;
    if (bulk) {
        mesh.hexes.resize(nh + (nq + 1) / 2);
        reader.decode_into(conn->offset, mesh.hexes.data(), 32 * nh + 16 * nq);
        // Node ids are range-checked for every reader by check_indices() in io::read.
        const auto* ids = reinterpret_cast<const Index*>(mesh.hexes.data());
        mesh.surface_quads.resize(nq);
        for (std::size_t q = 0; q < nq; ++q)
            std::memcpy(mesh.surface_quads[q].nodes.data(), ids + 8 * nh + 4 * q, 16);
        mesh.hexes.resize(nh);
    } else {
        c = reader.decode(conn->offset);
    }
    if (c.size() % cw != 0)
        throw InputError("the connectivity array has a partial value");
    const std::size_t nconn = c.size() / cw;
    const ArrayRef* block_ref = find("CellData", "block");
    const ArrayRef* entity_ref = find("CellData", "CellEntityIds");
    if ((block_ref && type_size(block_ref->type) == 0) ||
        (entity_ref && type_size(entity_ref->type) == 0))
        return fallback();
    const std::vector<long long> entity =
        entity_ref ? as_integers(reader.decode(entity_ref->offset), entity_ref->type)
                   : std::vector<long long>();
    const std::vector<long long> block =
        block_ref ? as_integers(reader.decode(block_ref->offset), block_ref->type) : entity;
    if ((entity_ref && entity.size() != nc) || (block_ref && block.size() != nc))
        throw InputError("a cell data array does not hold one value per cell");
    auto read_field_names = [&] {
        for (const auto& a : arrays)
            if (a.section == "FieldData" && a.type == "String") {
                if (a.name == "BlockNames")
                    read_names(reader.decode(a.offset), mesh.block_names);
                else if (a.name == "SurfaceNames")
                    read_names(reader.decode(a.offset), mesh.surface_names);
            }
    };
    if (bulk) {
        mesh.block.resize(nh);
        for (std::size_t k = 0; k < nh; ++k)
            mesh.block[k] = block.empty() ? 1 : static_cast<std::int32_t>(block[k]);
        for (std::size_t q = 0; q < nq; ++q)
            mesh.surface_quads[q].surface =
                entity.empty() ? 1 : static_cast<std::int32_t>(entity[nh + q]);
        read_field_names();
        return mesh;
    }
    // General path: any integer widths, any cell order; each array converted once.
    const std::vector<long long> conn_ids = as_integers(c, conn->type);
    const std::vector<long long> ends = as_integers(o, offs->type);
    std::map<int, long long> unsupported, skipped;
    mesh.hexes.reserve(nc);
    mesh.block.reserve(nc);
    long long start = 0;
    for (std::size_t cell = 0; cell < nc; ++cell) {
        const long long end = ends[cell];
        if (end < start || end > static_cast<long long>(nconn))
            throw InputError("cell " + std::to_string(cell) +
                             " has offsets outside the connectivity array");
        const long long n = end - start;
        const auto type = static_cast<unsigned char>(t[cell]);
        auto id = [&](int k) {
            const long long v = conn_ids[static_cast<std::size_t>(start + k)];
            if (v < 0 || v >= static_cast<long long>(np))
                throw InputError("cell " + std::to_string(cell) + " refers to point " +
                                 std::to_string(v) + " of " + std::to_string(np));
            return static_cast<Index>(v);
        };
        if ((type == vtk_hexahedron || type == vtk_voxel) && n == 8) {
            Hex h;
            for (int k = 0; k < 8; ++k)
                h[k] = id(k);
            if (type == vtk_voxel)
                h = {h[0], h[1], h[3], h[2], h[4], h[5], h[7], h[6]};
            mesh.add_hex(h, block.empty() ? 1 : static_cast<std::int32_t>(block[cell]));
        } else if (type == vtk_quad && n == 4) {
            mesh.surface_quads.push_back(
                {{id(0), id(1), id(2), id(3)},
                 entity.empty() ? 1 : static_cast<std::int32_t>(entity[cell])});
        } else if (vtkCellTypes::GetDimension(type) == 3) {
            ++unsupported[type];
        } else {
            ++skipped[type];
        }
        start = end;
    }
    tally_vtk_cells(unsupported, skipped, report);
    read_field_names();
    return mesh;
}

} // namespace hexdual::io::detail
