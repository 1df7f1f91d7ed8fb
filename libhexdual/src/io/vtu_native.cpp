// .vtu without an intermediate vtkUnstructuredGrid, read and written straight from and into
// HexMesh arrays. The writer uses VTK's appended layout (version 0.1, end offsets, LZ4 blocks
// behind UInt64 headers). The reader takes every layout VTK's XML writer makes: ASCII, inline
// base64, raw or base64 appended data; no compressor, zlib, LZ4 or LZMA; UInt32 or UInt64
// headers; either byte order; any number of pieces. It is hexdual's own because VTK's reader
// trusts the sizes a file declares: fuzzing found it crashing or asking for gigabytes on
// damaged files of a few kilobytes. Here every count and header is checked against what the
// file holds before anything is sized by it.
#include "formats.hpp"

#include <lz4.h>
#include <lzma.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <charconv>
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
constexpr unsigned char vtk_quadratic_quad = 23, vtk_quadratic_hexahedron = 25;

// ---- writing -------------------------------------------------------------------------------

// The arrays of a .vtu, in the order the writer appends them.
enum ArrayId : std::size_t {
    block_names_array,
    surface_names_array,
    entity_array,
    points_array,
    connectivity_array,
    offsets_array,
    types_array,
    array_count
};

// LZ4 of one block (at most block_size bytes), appended to `out`; its compressed size.
std::size_t pack_block(const char* src, std::size_t n, Bytes& out) {
    const std::size_t at = out.size();
    out.resize(at + static_cast<std::size_t>(LZ4_compressBound(static_cast<int>(n))));
    const int c = LZ4_compress_default(src, out.data() + at, static_cast<int>(n),
                                       static_cast<int>(out.size() - at));
    if (c <= 0)
        throw InputError("LZ4 compression failed");
    out.resize(at + static_cast<std::size_t>(c));
    return static_cast<std::size_t>(c);
}

} // namespace
} // namespace hexdual::io::detail

namespace hexdual::io {

// Full blocks of the arrays of a mesh's .vtu, each compressed, with the bytes it was made from:
// the mesh's own arrays (points, connectivity and block ids of its hexes), or copies of those
// the writer computes (offsets and types of its hexes). Only the hexes' part of each array, the
// part a merged mesh that begins with this one has in common with it.
struct WriteAhead::Impl {
    struct Block {
        const char* source = nullptr; // block_size bytes
        detail::Bytes packed;
    };
    std::array<std::vector<Block>, detail::array_count> arrays;
    std::vector<std::int32_t> offsets;
    std::vector<unsigned char> types;
    mutable std::atomic<std::size_t> taken{0};
};

WriteAhead::WriteAhead(const HexMesh& mesh) : impl_(std::make_unique<Impl>()) {
    using namespace detail;
    Impl& im = *impl_;
    const std::size_t nh = mesh.hexes.size();
    im.offsets.resize(nh);
    for (std::size_t c = 0; c < nh; ++c)
        im.offsets[c] = static_cast<std::int32_t>(8 * (c + 1));
    im.types.assign(nh, vtk_hexahedron);
    auto add = [&](ArrayId id, const void* data, std::size_t bytes) {
        const auto* src = static_cast<const char*>(data);
        for (std::size_t b = 0; (b + 1) * block_size <= bytes; ++b) {
            Impl::Block blk;
            blk.source = src + b * block_size;
            pack_block(blk.source, block_size, blk.packed);
            im.arrays[id].push_back(std::move(blk));
        }
    };
    add(entity_array, mesh.block.data(), nh * 4);
    add(points_array, mesh.points.data(), mesh.points.size() * sizeof(Vec3));
    add(connectivity_array, mesh.hexes.data(), nh * sizeof(Hex));
    add(offsets_array, im.offsets.data(), nh * 4);
    add(types_array, im.types.data(), nh);
}

WriteAhead::~WriteAhead() = default;

std::size_t WriteAhead::blocks() const {
    std::size_t n = 0;
    for (const auto& a : impl_->arrays)
        n += a.size();
    return n;
}

std::size_t WriteAhead::blocks_taken() const {
    return impl_->taken;
}

} // namespace hexdual::io

namespace hexdual::io::detail {
namespace {

class AppendedWriter {
public:
    AppendedWriter(std::size_t expected_bytes, const WriteAhead::Impl* ahead) : ahead_(ahead) {
        out_.reserve(expected_bytes + expected_bytes / 200 + 4096); // LZ4's worst case is +0.4%
    }
    // One piece of an array's bytes.
    struct Segment {
        const void* data;
        std::size_t bytes;
    };
    // Appends one array's bytes, LZ4-compressed in blocks, the segments one after the other
    // (without joining them first but for the blocks where one ends and the next starts);
    // returns its offset. A block made ahead from the same bytes is taken as it is (and written
    // from where it is).
    std::size_t add(ArrayId id, std::initializer_list<Segment> parts) {
        const std::size_t offset = size();
        std::size_t total = 0;
        for (const Segment& s : parts)
            total += s.bytes;
        const std::size_t nblocks = (total + block_size - 1) / block_size;
        const std::size_t header_at = out_.size();
        std::vector<std::uint64_t> header(3 + nblocks);
        header[0] = nblocks;
        header[1] = block_size;
        header[2] = total % block_size;
        out_.resize(out_.size() + header.size() * 8);
        const auto* made = ahead_ ? &ahead_->arrays[id] : nullptr;
        std::vector<char> joint;
        const Segment* seg = parts.begin();
        std::size_t seg_at = 0; // where *seg starts in the array
        for (std::size_t b = 0; b < nblocks; ++b) {
            const std::size_t at = b * block_size, n = std::min(block_size, total - at);
            while (at >= seg_at + seg->bytes) { // (an empty segment is passed over)
                seg_at += seg->bytes;
                ++seg;
            }
            const char* block = nullptr;
            if (at + n <= seg_at + seg->bytes) {
                block = static_cast<const char*>(seg->data) + (at - seg_at);
            } else {
                joint.resize(n);
                std::size_t done = 0, from = at - seg_at;
                for (const Segment* t = seg; done < n; ++t, from = 0) {
                    const std::size_t k = std::min(t->bytes - from, n - done);
                    if (k > 0) // (an empty segment may have no data at all)
                        std::memcpy(joint.data() + done, static_cast<const char*>(t->data) + from,
                                    k);
                    done += k;
                }
                block = joint.data();
            }
            if (made && b < made->size() && n == block_size &&
                ((*made)[b].source == block || std::memcmp((*made)[b].source, block, n) == 0)) {
                const Bytes& p = (*made)[b].packed;
                taken_.push_back({out_.size(), &p});
                taken_bytes_ += p.size();
                header[3 + b] = p.size();
                ++ahead_->taken;
                continue;
            }
            header[3 + b] = pack_block(block, n, out_);
        }
        std::memcpy(out_.data() + header_at, header.data(), header.size() * 8);
        return offset;
    }
    // Bytes appended so far.
    std::size_t size() const { return out_.size() + taken_bytes_; }
    // Writes them: the compressed bytes, with each block taken from ahead where it goes.
    void write_to(std::ostream& os) const {
        std::size_t from = 0;
        for (const auto& [at, p] : taken_) {
            os.write(out_.data() + from, static_cast<std::streamsize>(at - from));
            os.write(p->data(), static_cast<std::streamsize>(p->size()));
            from = at;
        }
        os.write(out_.data() + from, static_cast<std::streamsize>(out_.size() - from));
    }

private:
    const WriteAhead::Impl* ahead_;
    Bytes out_; // what is not taken from ahead
    // Blocks taken from ahead: each goes before the byte of out_ at which it was taken.
    std::vector<std::pair<std::size_t, const Bytes*>> taken_;
    std::size_t taken_bytes_ = 0;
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
    std::size_t text = 0, text_end = 0; // the character data after the tag, up to the next '<'
};

// The tags up to <AppendedData>, in order, with their attributes and the text that follows
// each (no nesting kept: the section an array belongs to is the last section tag before it).
std::optional<std::vector<Tag>> scan_tags(std::string_view xml) {
    std::vector<Tag> tags;
    std::size_t pos = 0;
    while ((pos = xml.find('<', pos)) != std::string_view::npos) {
        const std::size_t end = xml.find('>', pos);
        if (end == std::string_view::npos)
            return std::nullopt;
        const std::string_view body = xml.substr(pos + 1, end - pos - 1);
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
            if (close == std::string_view::npos)
                return std::nullopt;
            t.attributes[key] = std::string(body.substr(i + 1, close - i - 1));
            i = close + 1;
        }
        t.text = end + 1;
        t.text_end = std::min(xml.find('<', end + 1), xml.size());
        tags.push_back(std::move(t));
        if (tags.back().name == "AppendedData")
            break;
    }
    return tags;
}

struct ArrayRef {
    int piece = -1; // the grid's own <FieldData> is in no piece
    std::string section, type, name, format;
    std::size_t offset = 0, components = 1;
    std::size_t text = 0, text_end = 0; // where an inline (ascii, binary) array's text lies
};

// Bytes per value; 0 for types whose values hexdual does not read (Bit).
std::size_t type_size(const std::string& type) {
    if (type == "Int8" || type == "UInt8" || type == "String")
        return 1;
    if (type == "Int16" || type == "UInt16")
        return 2;
    if (type == "Int32" || type == "UInt32" || type == "Float32")
        return 4;
    if (type == "Int64" || type == "UInt64" || type == "Float64" || type == "IdType")
        return 8;
    return 0;
}

bool is_float(const std::string& type) {
    return type == "Float32" || type == "Float64";
}

// Calls f with a value of the C++ type that `type` names.
template <class F>
void with_type(const std::string& type, F&& f) {
    if (type == "Int8")
        f(std::int8_t{});
    else if (type == "UInt8" || type == "String")
        f(std::uint8_t{});
    else if (type == "Int16")
        f(std::int16_t{});
    else if (type == "UInt16")
        f(std::uint16_t{});
    else if (type == "Int32")
        f(std::int32_t{});
    else if (type == "UInt32")
        f(std::uint32_t{});
    else if (type == "Int64" || type == "IdType")
        f(std::int64_t{});
    else if (type == "UInt64")
        f(std::uint64_t{});
    else if (type == "Float32")
        f(float{});
    else
        f(double{});
}

// All values of an integer array as int64 (one switch on the type, then a plain loop).
std::vector<long long> as_integers(const Bytes& bytes, const std::string& type) {
    const std::size_t w = type_size(type);
    std::vector<long long> r(w ? bytes.size() / w : 0);
    with_type(type, [&](auto v) {
        for (std::size_t i = 0; i < r.size(); ++i) {
            std::memcpy(&v, bytes.data() + i * sizeof(v), sizeof(v));
            r[i] = static_cast<long long>(v);
        }
    });
    return r;
}

// Compressed arrays are blocks behind a header: block count, block size, last block size, then
// each block's compressed size. No valid stream expands more than its compressor allows (LZ4
// 255 times, zlib 1032; xz's LZMA2 more, bounded here generously), so a header claiming more
// is corrupt, whatever it says.
std::uint64_t max_expansion(const std::string& compressor) {
    if (compressor == "vtkLZ4DataCompressor")
        return 256;
    if (compressor == "vtkZLibDataCompressor")
        return 1100;
    return std::uint64_t{1} << 15;
}

// The raw layout of an array: a header of 4- or 8-byte words in the file's byte order, then the
// data (compressed in blocks, or plain behind a byte count).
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
        const Blocks b = blocks(at);
        const bool direct = dst && dst_bytes == b.total && b.total > 0;
        Bytes out(direct ? 0 : b.total);
        char* target = direct ? static_cast<char*>(dst) : out.data();
        std::uint64_t put = 0;
        for (std::size_t k = 0; k < b.compressed.size(); ++k) {
            const std::uint64_t n = k + 1 == b.compressed.size() ? b.total - put : b.size;
            need(at, b.compressed[k]);
            if (!inflate(data_.data() + at, b.compressed[k], target + put, n))
                throw InputError("a compressed block of an array does not decompress");
            at += b.compressed[k];
            put += n;
        }
        return out;
    }

    // The decoded size of the array at `offset`, from its header alone.
    std::uint64_t decoded_size(std::size_t offset) const {
        std::size_t at = start(offset);
        return compressor_.empty() ? header(at) : blocks(at).total;
    }

private:
    struct Blocks {
        std::uint64_t total = 0, size = 0;
        std::vector<std::uint64_t> compressed;
    };
    const Bytes& data_;
    std::size_t base_;
    bool header64_;
    bool big_endian_;
    std::string compressor_;

    std::size_t start(std::size_t offset) const {
        if (base_ > data_.size() || offset > data_.size() - base_)
            throw InputError("an array's offset points past the end of its data");
        return base_ + offset;
    }
    // Reads a compressed array's header at `at`, advancing past it.
    Blocks blocks(std::size_t& at) const {
        const std::uint64_t nblocks = header(at), bsize = header(at), last = header(at);
        const std::uint64_t w = header64_ ? 8 : 4;
        if (nblocks > (data_.size() - at) / w || bsize == 0 || bsize > (std::uint64_t{1} << 31) ||
            last > bsize)
            throw InputError("corrupt compressed array header (" + std::to_string(nblocks) +
                             " blocks of " + std::to_string(bsize) + " bytes)");
        Blocks b;
        b.size = bsize;
        b.compressed.resize(nblocks);
        std::uint64_t compressed = 0;
        for (auto& c : b.compressed) {
            c = header(at);
            if (c > data_.size())
                throw InputError("a compressed block is larger than the file");
            compressed += c;
        }
        b.total = nblocks == 0 ? 0 : (nblocks - 1) * bsize + (last ? last : bsize);
        if (b.total > max_expansion(compressor_) * compressed + 64)
            throw InputError("a compressed array claims " + std::to_string(b.total) +
                             " bytes, more than its " + std::to_string(compressed) +
                             " compressed bytes can hold");
        return b;
    }
    void need(std::size_t at, std::uint64_t n) const {
        if (at > data_.size() || n > data_.size() - at)
            throw InputError("an array's data ends early (truncated file?)");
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
        if (compressor_ == "vtkLZMADataCompressor") {
            std::uint64_t memory = std::uint64_t{1} << 28; // xz's presets need at most 64 MB
            std::size_t in = 0, out = 0;
            return lzma_stream_buffer_decode(
                       &memory, 0, nullptr, reinterpret_cast<const std::uint8_t*>(src), &in, n,
                       reinterpret_cast<std::uint8_t*>(dst), &out, m) == LZMA_OK &&
                   out == m;
        }
        uLongf got = static_cast<uLongf>(m);
        return uncompress(reinterpret_cast<Bytef*>(dst), &got, reinterpret_cast<const Bytef*>(src),
                          static_cast<uLong>(n)) == Z_OK &&
               got == m;
    }
};

// Base64 as VTK writes it: streams one after another, each padded to whole groups of four
// characters (a compressed array's header is one stream and its blocks another; a plain
// array's byte count and bytes are one).
class Base64Text {
public:
    explicit Base64Text(std::string_view text) : text_(text) {}

    // Appends decoded bytes to `out` until it holds at least `want` (whole groups).
    void read_to(Bytes& out, std::uint64_t want) {
        if (want <= out.size())
            return;
        if ((want - out.size() + 2) / 3 * 4 > text_.size() - pos_)
            throw InputError("an array's base64 text ends before the " + std::to_string(want) +
                             " bytes its header implies (truncated or damaged file?)");
        out.reserve(static_cast<std::size_t>(want) + 2);
        while (out.size() < want) {
            int v[4];
            for (int k = 0; k < 4; ++k)
                v[k] = value(text_[pos_ + static_cast<std::size_t>(k)]);
            const int n = v[2] == pad ? 1 : v[3] == pad ? 2 : 3;
            if (v[0] < 0 || v[1] < 0 || (n == 1 && v[3] != pad) || (n > 1 && v[2] < 0) ||
                (n > 2 && v[3] < 0))
                throw InputError("an array's base64 text holds a character that is not base64 "
                                 "(at character " +
                                 std::to_string(pos_) + " of the array)");
            pos_ += 4;
            const unsigned bits = (static_cast<unsigned>(v[0]) << 18) |
                                  (static_cast<unsigned>(v[1]) << 12) |
                                  (static_cast<unsigned>(std::max(v[2], 0)) << 6) |
                                  static_cast<unsigned>(std::max(v[3], 0));
            out.push_back(static_cast<char>(bits >> 16));
            if (n > 1)
                out.push_back(static_cast<char>(bits >> 8));
            if (n > 2)
                out.push_back(static_cast<char>(bits));
        }
    }

private:
    static constexpr int pad = 64;
    static int value(char c) {
        if (c >= 'A' && c <= 'Z')
            return c - 'A';
        if (c >= 'a' && c <= 'z')
            return c - 'a' + 26;
        if (c >= '0' && c <= '9')
            return c - '0' + 52;
        return c == '+' ? 62 : c == '/' ? 63 : c == '=' ? pad : -1;
    }
    std::string_view text_;
    std::size_t pos_ = 0;
};

// An array's base64 text as its raw layout (header words, then data), read only as far as the
// header says, and never further than the text goes.
Bytes raw_from_base64(std::string_view text, bool header64, bool compressed, bool big_endian) {
    const std::size_t w = header64 ? 8 : 4;
    auto word = [&](const Bytes& b, std::size_t k) {
        std::uint64_t v = 0;
        for (std::size_t i = 0; i < w; ++i)
            v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[k * w + i]))
                 << (8 * (big_endian ? w - 1 - i : i));
        return v;
    };
    Base64Text in(text);
    Bytes raw;
    if (!compressed) {
        in.read_to(raw, w);
        const std::uint64_t n = word(raw, 0);
        if (n > text.size())
            throw InputError("an array's base64 text ends before the " + std::to_string(n) +
                             " bytes its header claims (" + std::to_string(text.size()) +
                             " characters)");
        in.read_to(raw, w + n);
        raw.resize(static_cast<std::size_t>(w + n));
        return raw;
    }
    in.read_to(raw, 3 * w);
    const std::uint64_t nblocks = word(raw, 0);
    if (nblocks > text.size())
        throw InputError("corrupt compressed array header (" + std::to_string(nblocks) +
                         " blocks in a text of " + std::to_string(text.size()) + " characters)");
    const std::uint64_t header = (3 + nblocks) * w;
    in.read_to(raw, header);
    std::uint64_t compressed_bytes = 0;
    for (std::uint64_t k = 0; k < nblocks; ++k) {
        const std::uint64_t c = word(raw, static_cast<std::size_t>(3 + k));
        if (c > text.size())
            throw InputError("an array's base64 text ends before the " + std::to_string(c) +
                             " bytes a compressed block claims (" + std::to_string(text.size()) +
                             " characters)");
        compressed_bytes += c;
    }
    in.read_to(raw, header + compressed_bytes);
    raw.resize(static_cast<std::size_t>(header + compressed_bytes));
    return raw;
}

// The values of an ASCII array, as bytes in this machine's order. VTK writes a string array as
// the codes of its characters, each string ended by a 0.
Bytes parse_ascii(std::string_view text, const std::string& type, const std::string& name) {
    Bytes out;
    with_type(type, [&](auto v) {
        using T = decltype(v);
        std::size_t pos = 0, count = 0;
        while (true) {
            while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos])))
                ++pos;
            if (pos == text.size())
                break;
            const char* first = text.data() + pos;
            const char* last = text.data() + text.size();
            const std::from_chars_result r = std::from_chars(first, last, v);
            if (r.ec != std::errc() ||
                (r.ptr != last && !std::isspace(static_cast<unsigned char>(*r.ptr))))
                throw InputError("value " + std::to_string(count) + " of the ASCII array '" + name +
                                 "' is not a " + type + " (\"" + std::string(text.substr(pos, 20)) +
                                 "\")");
            out.resize(out.size() + sizeof(T));
            std::memcpy(out.data() + out.size() - sizeof(T), &v, sizeof(T));
            pos = static_cast<std::size_t>(r.ptr - text.data());
            ++count;
        }
    });
    return out;
}

void swap_bytes(Bytes& b, std::size_t width) {
    if (width <= 1)
        return;
    for (std::size_t i = 0; i + width <= b.size(); i += width)
        std::reverse(b.begin() + static_cast<std::ptrdiff_t>(i),
                     b.begin() + static_cast<std::ptrdiff_t>(i + width));
}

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

void write_vtu_native(const HexMesh& mesh, const std::filesystem::path& file,
                      const WriteAhead* ahead, const MidEdgeNodes* mid) {
    write_vtu_native(nullptr, mesh, file, ahead, mid);
}

void write_vtu_native(const HexMesh* first, const HexMesh& mesh, const std::filesystem::path& file,
                      const WriteAhead* ahead, const MidEdgeNodes* mid) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Hex) == 8 * sizeof(Index));
    static const HexMesh none;
    const HexMesh& f = first ? *first : none;
    if (mid && first)
        throw std::logic_error("write_vtu_native: quadratic cells from one mesh only");
    if (mid)
        ahead = nullptr; // (blocks made ahead hold linear cells)
    const std::size_t hex_nodes = mid ? 20 : 8, quad_nodes = mid ? 8 : 4;
    const std::size_t nh = f.hexes.size() + mesh.hexes.size(), nq = mesh.surface_quads.size(),
                      nc = nh + nq,
                      np = f.points.size() + mesh.points.size() + (mid ? mid->points.size() : 0);
    AppendedWriter app(np * sizeof(Vec3) + nh * 41 + nq * 25, ahead ? &ahead->impl() : nullptr);
    const std::string block_names = joined_names(mesh.block_names);
    const std::string surface_names = joined_names(mesh.surface_names);
    const std::size_t off_bnames =
        app.add(block_names_array, {{block_names.data(), block_names.size()}});
    const std::size_t off_snames =
        app.add(surface_names_array, {{surface_names.data(), surface_names.size()}});
    std::vector<std::int32_t> ints(nq);
    for (std::size_t q = 0; q < nq; ++q)
        ints[q] = mesh.surface_quads[q].surface;
    const std::size_t off_entity =
        app.add(entity_array, {{f.block.data(), f.block.size() * 4},
                               {mesh.block.data(), mesh.block.size() * 4},
                               {ints.data(), nq * 4}});
    const std::size_t off_points = app.add(
        points_array,
        {{f.points.data(), f.points.size() * sizeof(Vec3)},
         {mesh.points.data(), mesh.points.size() * sizeof(Vec3)},
         {mid ? mid->points.data() : nullptr, mid ? mid->points.size() * sizeof(Vec3) : 0}});
    if (hex_nodes * nh + quad_nodes * nq >
        static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw InputError("the mesh is too large for 32-bit .vtu offsets");
    // The hexes' connectivity as it is, then the quads'; with mid-edge nodes, each cell's
    // corners and then its edges' nodes.
    std::vector<Index> quads(quad_nodes * nq), quadratic_hexes(mid ? 20 * nh : 0);
    for (std::size_t q = 0; q < nq; ++q) {
        std::memcpy(quads.data() + quad_nodes * q, mesh.surface_quads[q].nodes.data(), 16);
        if (mid)
            std::memcpy(quads.data() + 8 * q + 4, mid->quads[q].data(), 16);
    }
    for (std::size_t h = 0; mid && h < nh; ++h) {
        std::memcpy(quadratic_hexes.data() + 20 * h, mesh.hexes[h].data(), 32);
        std::memcpy(quadratic_hexes.data() + 20 * h + 8, mid->hexes[h].data(), 48);
    }
    const std::size_t off_conn =
        mid ? app.add(connectivity_array, {{quadratic_hexes.data(), quadratic_hexes.size() * 4},
                                           {quads.data(), quads.size() * 4}})
            : app.add(connectivity_array, {{f.hexes.data(), f.hexes.size() * sizeof(Hex)},
                                           {mesh.hexes.data(), mesh.hexes.size() * sizeof(Hex)},
                                           {quads.data(), quads.size() * 4}});
    // The first hexes' offsets and types are those of any mesh (8, 16, ...; hexahedra): the ones
    // made ahead serve as they are, and their blocks are taken without comparing them.
    const WriteAhead::Impl* im = ahead ? &ahead->impl() : nullptr;
    const std::size_t same = im ? std::min(nh, im->offsets.size()) : 0;
    ints.resize(nc - same);
    for (std::size_t c = same; c < nh; ++c)
        ints[c - same] = static_cast<std::int32_t>(hex_nodes * (c + 1));
    for (std::size_t q = 0; q < nq; ++q)
        ints[nh - same + q] = static_cast<std::int32_t>(hex_nodes * nh + quad_nodes * (q + 1));
    const std::size_t off_offsets =
        app.add(offsets_array,
                {{im ? im->offsets.data() : nullptr, same * 4}, {ints.data(), ints.size() * 4}});
    std::vector<unsigned char> types(nc - same, mid ? vtk_quadratic_hexahedron : vtk_hexahedron);
    std::fill(types.begin() + static_cast<std::ptrdiff_t>(nh - same), types.end(),
              mid ? vtk_quadratic_quad : vtk_quad);
    const std::size_t off_types = app.add(
        types_array, {{im ? im->types.data() : nullptr, same}, {types.data(), types.size()}});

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
    xml += "</FieldData>\n<Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfCells=\"" +
           std::to_string(nc) + "\">\n<PointData>\n</PointData>\n";
    xml += "<CellData Scalars=\"CellEntityIds\">\n" + array("Int32", "CellEntityIds", off_entity) +
           "</CellData>\n<Points>\n" + array("Float64", "Points", off_points, 3) +
           "</Points>\n<Cells>\n" + array("Int32", "connectivity", off_conn) +
           array("Int32", "offsets", off_offsets) + array("UInt8", "types", off_types) +
           "</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
    std::ofstream out(file, std::ios::binary);
    out.write(xml.data(), static_cast<std::streamsize>(xml.size()));
    app.write_to(out);
    const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
    out.write(tail.data(), static_cast<std::streamsize>(tail.size()));
    out.close();
    if (!out)
        throw InputError("cannot write " + file.string() + " (disk full?)");
}

namespace {

// The layout of the binary data, as <VTKFile> and <AppendedData> name it.
struct Layout {
    bool header64 = false, big_endian = false, appended_base64 = false;
    std::string compressor;
    std::size_t appended = std::string_view::npos; // the first byte after the '_' marker
};

// Any array's values, whatever its format (ascii, inline base64, raw or base64 appended data,
// any compressor and byte order), as bytes in this machine's order. What is read is bounded by
// what the file holds: no header is trusted to size anything before it is checked.
class ArrayDecoder {
public:
    ArrayDecoder(const Bytes& file, const Layout& layout)
        : file_(file), layout_(layout),
          appended_(file, std::min(layout.appended, file.size()), layout.header64,
                    layout.compressor, layout.big_endian) {}

    // Raw appended data in this machine's order: decoded straight into the mesh's arrays.
    bool direct(const ArrayRef& a) const {
        return a.format == "appended" && !layout_.appended_base64 && !layout_.big_endian &&
               layout_.appended != std::string_view::npos;
    }
    // The decoded size from the array's header, where that costs nothing.
    std::optional<std::uint64_t> decoded_size(const ArrayRef& a) const {
        if (!direct(a))
            return std::nullopt;
        return appended_.decoded_size(a.offset);
    }

    Bytes decode(const ArrayRef& a) const {
        if (a.format == "ascii")
            return parse_ascii(text(a), a.type, a.name);
        Bytes b;
        if (a.format == "appended") {
            if (layout_.appended == std::string_view::npos)
                throw InputError("the array '" + a.name +
                                 "' is in the appended data, but the file has none");
            if (layout_.appended_base64) {
                const std::string_view all(file_.data() + layout_.appended,
                                           file_.size() - layout_.appended);
                if (a.offset >= all.size())
                    throw InputError("the array '" + a.name +
                                     "' has an offset past the end of the appended data");
                b = from_base64(all.substr(a.offset));
            } else {
                b = appended_.decode(a.offset);
            }
        } else if (a.format == "binary") {
            std::string packed;
            packed.reserve(a.text_end - a.text);
            for (const char c : text(a))
                if (!std::isspace(static_cast<unsigned char>(c)))
                    packed += c;
            b = from_base64(packed);
        } else {
            throw InputError("the array '" + a.name + "' has format \"" + a.format +
                             "\"; VTK's formats are ascii, binary and appended");
        }
        if (layout_.big_endian)
            swap_bytes(b, type_size(a.type));
        return b;
    }

    void decode_into(const ArrayRef& a, void* dst, std::size_t bytes) const {
        if (direct(a))
            return appended_.decode_into(a.offset, dst, bytes);
        const Bytes b = decode(a);
        if (b.size() != bytes)
            throw InputError("the array '" + a.name + "' holds " + std::to_string(b.size()) +
                             " bytes, not the " + std::to_string(bytes) +
                             " its declaration implies");
        std::memcpy(dst, b.data(), bytes);
    }

private:
    const Bytes& file_;
    Layout layout_;
    AppendedReader appended_;

    std::string_view text(const ArrayRef& a) const {
        return std::string_view(file_.data(), file_.size()).substr(a.text, a.text_end - a.text);
    }
    Bytes from_base64(std::string_view text) const {
        const Bytes raw = raw_from_base64(text, layout_.header64, !layout_.compressor.empty(),
                                          layout_.big_endian);
        return AppendedReader(raw, 0, layout_.header64, layout_.compressor, layout_.big_endian)
            .decode(0);
    }
};

// What a VTK unstructured grid file must look like before any of its data is read: InputError
// naming the first thing that is off.
void check_structure(const std::vector<Tag>& tags, std::string_view xml, std::size_t file_size) {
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
    // A count of at most `most`; `too_many`, if given, is the message for one that is larger.
    auto count = [&](const Tag& t, const char* k, std::size_t most,
                     const char* too_many = nullptr) {
        const auto v = get(t, k);
        const bool digits = v && !v->empty() && v->size() <= 19 &&
                            v->find_first_not_of("0123456789") == std::string::npos;
        if (digits && std::stoull(*v) <= most)
            return;
        if (digits && too_many)
            throw InputError(std::string(too_many) + " (" + k + "=\"" + *v + "\" in a file of " +
                             std::to_string(file_size) + " bytes)");
        throw InputError("<" + t.name + "> has " + k + "=\"" + v.value_or("").substr(0, 40) +
                         "\", which is not a count this file can hold");
    };
    static const std::set<std::string> elements = {
        "VTKFile",      "UnstructuredGrid", "FieldData", "Piece",     "PointData",
        "CellData",     "Points",           "Cells",     "DataArray", "Array",
        "AppendedData", "InformationKey",   "Value"};
    int files = 0, pieces = 0;
    for (const Tag& t : tags) {
        if (!elements.count(t.name))
            throw InputError("the file holds an element <" + t.name.substr(0, 40) +
                             ">, which a VTK unstructured grid does not have");
        if (t.name == "VTKFile") {
            ++files;
            if (get(t, "type") != std::optional<std::string>("UnstructuredGrid"))
                throw InputError("<VTKFile> is not of type \"UnstructuredGrid\"");
            if (const auto c = get(t, "compressor"); c && !compressors.count(*c))
                throw InputError("<VTKFile> names an unknown compressor \"" + c->substr(0, 40) +
                                 "\"");
            if (const auto h = get(t, "header_type"); h && *h != "UInt32" && *h != "UInt64")
                throw InputError("<VTKFile> has header_type \"" + h->substr(0, 40) + "\"");
            if (const auto b = get(t, "byte_order"); b && *b != "LittleEndian" && *b != "BigEndian")
                throw InputError("<VTKFile> has byte_order \"" + b->substr(0, 40) + "\"");
            if (!get(t, "byte_order") &&
                (xml.find("format=\"binary\"") != std::string_view::npos ||
                 xml.find("format=\"appended\"") != std::string_view::npos))
                throw InputError("<VTKFile> has no byte_order, which its binary data needs");
        } else if (t.name == "Piece") {
            ++pieces;
            for (const char* k : {"NumberOfPoints", "NumberOfCells"})
                count(t, k, 64 * file_size,
                      "the piece declares more points or cells than the file can hold");
        } else if (t.name == "DataArray" || t.name == "Array") {
            const std::string name = get(t, "Name").value_or("").substr(0, 40);
            const auto type = get(t, "type");
            if (!type || !types.count(*type))
                throw InputError("<" + t.name + " Name=\"" + name + "\"> has no known type");
            const auto f = get(t, "format");
            if (!f || !formats.count(*f))
                throw InputError("<" + t.name + " Name=\"" + name + "\"> has format \"" +
                                 f.value_or("").substr(0, 20) +
                                 "\"; VTK's formats are ascii, binary and appended");
            if (get(t, "NumberOfComponents"))
                count(t, "NumberOfComponents", 1024);
            if (get(t, "NumberOfTuples"))
                count(t, "NumberOfTuples", 64 * file_size);
            if (*f == "appended")
                count(t, "offset", file_size);
        } else if (t.name == "AppendedData") {
            if (const auto e = get(t, "encoding"); e && *e != "raw" && *e != "base64")
                throw InputError("<AppendedData> has an unknown encoding \"" + e->substr(0, 20) +
                                 "\"");
        }
    }
    if (files != 1 || pieces < 1)
        throw InputError("the file does not hold one <VTKFile> with a <Piece>");
}

// A file cut short may still hold every array it needs to be read: an ASCII file cut between
// two cell arrays loses the second (the surface ids, say) without a sign. VTK's own reader,
// an XML parser, refuses such a file; so does this one: the file must end with </VTKFile>.
void check_whole(std::string_view xml) {
    const std::size_t end = xml.find_last_not_of(" \t\r\n");
    const std::size_t close = xml.rfind("</VTKFile");
    const bool whole = close != std::string_view::npos && end != std::string_view::npos &&
                       xml[end] == '>' &&
                       xml.substr(close + 9, end - close - 9).find_first_not_of(" \t\r\n") ==
                           std::string_view::npos;
    if (!whole)
        throw InputError("not a whole .vtu file: it ends before its closing </VTKFile> tag, so "
                         "what followed (cell arrays with the block or surface ids, say) may be "
                         "lost; copy or write it again");
}

// Coordinates of any numeric type as Vec3s.
void read_points(const ArrayDecoder& dec, const ArrayRef& pts, std::size_t np, Vec3* out) {
    if (pts.type == "Float64") {
        if (const auto size = dec.decoded_size(pts); size && *size != np * sizeof(Vec3))
            throw InputError("the Points array does not hold the " + std::to_string(np) +
                             " points the piece declares");
        dec.decode_into(pts, out, np * sizeof(Vec3));
        return;
    }
    const Bytes p = dec.decode(pts);
    const std::size_t w = type_size(pts.type);
    if (w == 0 || pts.type == "String" || p.size() != np * 3 * w)
        throw InputError("the Points array does not hold the " + std::to_string(np) +
                         " points the piece declares");
    with_type(pts.type, [&](auto v) {
        for (std::size_t i = 0; i < 3 * np; ++i) {
            std::memcpy(&v, p.data() + i * sizeof(v), sizeof(v));
            (&out[i / 3].x)[i % 3] = static_cast<double>(v);
        }
    });
}

} // namespace

HexMesh read_vtu_native(const std::filesystem::path& file, ReadReport& report) {
    std::ifstream in(file, std::ios::binary);
    Bytes bytes(static_cast<std::size_t>(std::filesystem::file_size(file)));
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (static_cast<std::size_t>(in.gcount()) != bytes.size())
        throw InputError("the file could not be read in full");
    const std::string_view view(bytes.data(), bytes.size());
    if (view.find("<VTKFile") == std::string_view::npos)
        throw InputError("not a VTK XML file (no <VTKFile> element)");
    check_whole(view);
    const auto tags = scan_tags(view);
    if (!tags)
        throw InputError("the XML is malformed (an unterminated tag or attribute)");
    check_structure(*tags, view, bytes.size());

    auto attr = [](const Tag* t, const char* k) {
        if (!t)
            return std::string();
        auto it = t->attributes.find(k);
        return it == t->attributes.end() ? std::string() : it->second;
    };
    Layout layout;
    std::vector<const Tag*> pieces;
    std::vector<ArrayRef> arrays;
    std::string section;
    for (const Tag& t : *tags) {
        if (t.name == "VTKFile") {
            layout.header64 = attr(&t, "header_type") == "UInt64";
            layout.big_endian = attr(&t, "byte_order") == "BigEndian";
            layout.compressor = attr(&t, "compressor");
        } else if (t.name == "Piece") {
            pieces.push_back(&t);
            section.clear();
        } else if (t.name == "Points" || t.name == "Cells" || t.name == "CellData" ||
                   t.name == "PointData" || t.name == "FieldData") {
            section = t.name;
        } else if (t.name == "DataArray" || t.name == "Array") {
            const std::string comps = attr(&t, "NumberOfComponents");
            ArrayRef a{static_cast<int>(pieces.size()) - 1,
                       section,
                       attr(&t, "type"),
                       attr(&t, "Name"),
                       attr(&t, "format"),
                       to_size(attr(&t, "offset")),
                       comps.empty() ? 1 : to_size(comps),
                       t.text,
                       t.text_end};
            arrays.push_back(std::move(a));
        } else if (t.name == "AppendedData") {
            layout.appended_base64 = attr(&t, "encoding") == "base64";
            const std::size_t mark = view.find_first_not_of(" \t\r\n", t.text);
            if (mark == std::string_view::npos || view[mark] != '_')
                throw InputError("the appended data section has no '_' marker (truncated file?)");
            layout.appended = mark + 1;
        }
    }
    const ArrayDecoder dec(bytes, layout);

    HexMesh mesh;
    std::map<int, long long> unsupported, skipped;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
        const std::string where =
            pieces.size() == 1 ? std::string() : " of piece " + std::to_string(p);
        auto find = [&](const char* sec, const char* name) -> const ArrayRef* {
            for (const auto& a : arrays)
                if (a.piece == static_cast<int>(p) && a.section == sec && a.name == name)
                    return &a;
            return nullptr;
        };
        const ArrayRef* pts = nullptr;
        for (const auto& a : arrays)
            if (a.piece == static_cast<int>(p) && a.section == "Points")
                pts = &a;
        const std::size_t np = to_size(attr(pieces[p], "NumberOfPoints"));
        const std::size_t nc = to_size(attr(pieces[p], "NumberOfCells"));
        if (np == 0 && nc == 0)
            continue; // an empty piece, as parallel writers leave them
        if (!pts || pts->components != 3)
            throw InputError("the <Points>" + where + " have no array of 3 components");
        const ArrayRef* conn = find("Cells", "connectivity");
        const ArrayRef* offs = find("Cells", "offsets");
        const ArrayRef* types = find("Cells", "types");
        for (const auto& [a, name] : {std::pair{conn, "connectivity"}, std::pair{offs, "offsets"},
                                      std::pair{types, "types"}}) {
            if (nc > 0 && !a)
                throw InputError("the <Cells>" + where + " have no '" + name + "' array");
            if (a && (type_size(a->type) == 0 || is_float(a->type) || a->type == "String"))
                throw InputError("the '" + std::string(name) + "' array" + where + " has type " +
                                 a->type + "; cell arrays hold integers");
        }
        const std::size_t base = mesh.points.size();
        mesh.points.resize(base + np);
        read_points(dec, *pts, np, mesh.points.data() + base);
        if (nc == 0)
            continue;

        const Bytes t = dec.decode(*types);
        const std::vector<long long> type_of = as_integers(t, types->type);
        const Bytes o = dec.decode(*offs);
        std::vector<long long> ends = as_integers(o, offs->type);
        if (ends.size() == nc + 1 && ends[0] == 0)
            ends.erase(ends.begin()); // offsets that start with 0, as VTK holds them in memory
        if (type_of.size() != nc || ends.size() != nc)
            throw InputError("the cell arrays" + where + " do not hold the " + std::to_string(nc) +
                             " cells declared (types: " + std::to_string(type_of.size()) +
                             ", offsets: " + std::to_string(ends.size()) + ")");
        const ArrayRef* block_ref = find("CellData", "block");
        const ArrayRef* entity_ref = find("CellData", "CellEntityIds");
        for (const ArrayRef* a : {block_ref, entity_ref})
            if (a && (type_size(a->type) == 0 || a->type == "String"))
                throw InputError("the cell data array '" + a->name + "'" + where + " has type " +
                                 a->type + ", not an integer type");

        // nh hexes followed by nq quads with 32-bit arrays (what hexdual writes, and what VTK
        // writes for such a mesh) decode straight into the hex array, sized to hold the quads'
        // tail too; the quads are then moved out and the array shrunk.
        std::size_t nh = 0;
        while (nh < nc && type_of[nh] == vtk_hexahedron)
            ++nh;
        const std::size_t nq = nc - nh;
        bool bulk = pieces.size() == 1 && conn->type == "Int32" &&
                    dec.decoded_size(*conn) == 32 * nh + 16 * nq;
        for (std::size_t k = 0; k < nc && bulk; ++k)
            bulk =
                (k < nh || type_of[k] == vtk_quad) &&
                ends[k] == static_cast<long long>(k < nh ? 8 * (k + 1) : 8 * nh + 4 * (k + 1 - nh));
        std::vector<long long> entity, block;
        auto cell_values = [&] {
            entity = entity_ref ? as_integers(dec.decode(*entity_ref), entity_ref->type)
                                : std::vector<long long>();
            block = block_ref ? as_integers(dec.decode(*block_ref), block_ref->type) : entity;
            if ((entity_ref && entity.size() != nc) || (block_ref && block.size() != nc))
                throw InputError("a cell data array" + where + " does not hold one value per cell");
        };
        if (bulk) {
            mesh.hexes.resize(nh + (nq + 1) / 2);
            dec.decode_into(*conn, mesh.hexes.data(), 32 * nh + 16 * nq);
            // Node ids are range-checked for every reader by check_indices() in io::read.
            const auto* ids = reinterpret_cast<const Index*>(mesh.hexes.data());
            mesh.surface_quads.resize(nq);
            for (std::size_t q = 0; q < nq; ++q)
                std::memcpy(mesh.surface_quads[q].nodes.data(), ids + 8 * nh + 4 * q, 16);
            mesh.hexes.resize(nh);
            cell_values();
            mesh.block.resize(nh);
            for (std::size_t k = 0; k < nh; ++k)
                mesh.block[k] = block.empty() ? 1 : static_cast<std::int32_t>(block[k]);
            for (std::size_t q = 0; q < nq; ++q)
                mesh.surface_quads[q].surface =
                    entity.empty() ? 1 : static_cast<std::int32_t>(entity[nh + q]);
            continue;
        }
        // General path: any integer widths, any cell order, any number of pieces.
        const std::vector<long long> conn_ids = as_integers(dec.decode(*conn), conn->type);
        cell_values();
        mesh.hexes.reserve(mesh.hexes.size() + nc);
        mesh.block.reserve(mesh.block.size() + nc);
        long long start = 0;
        for (std::size_t cell = 0; cell < nc; ++cell) {
            const long long end = ends[cell];
            if (end < start)
                throw InputError("cell " + std::to_string(cell) + where + ": its cell offset " +
                                 std::to_string(end) + " is below the one before it (" +
                                 std::to_string(start) + ")");
            if (end > static_cast<long long>(conn_ids.size()))
                throw InputError("cell " + std::to_string(cell) + where + ": its cell offset " +
                                 std::to_string(end) + " goes past the " +
                                 std::to_string(conn_ids.size()) +
                                 " values of the connectivity array");
            const long long n = end - start;
            const long long type = type_of[cell];
            auto id = [&](int k) {
                const long long v = conn_ids[static_cast<std::size_t>(start + k)];
                if (v < 0 || v >= static_cast<long long>(np))
                    throw InputError("cell " + std::to_string(cell) + where + " refers to point " +
                                     std::to_string(v) + " of " + std::to_string(np));
                return static_cast<Index>(base + static_cast<std::size_t>(v));
            };
            const int quadratic = vtk_quadratic_hex_nodes(type);
            if (((type == vtk_hexahedron || type == vtk_voxel) && n == 8) ||
                (quadratic > 0 && n == quadratic)) {
                Hex h;
                for (int k = 0; k < 8; ++k)
                    h[k] = id(k);
                if (type == vtk_voxel)
                    h = {h[0], h[1], h[3], h[2], h[4], h[5], h[7], h[6]};
                mesh.add_hex(h, block.empty() ? 1 : static_cast<std::int32_t>(block[cell]));
                if (quadratic > 0) {
                    ++report.quadratic_hexes[vtk_cell_name(static_cast<int>(type))];
                    std::array<Index, 12> mids;
                    for (int i = 0; i < 12; ++i)
                        mids[i] = id(8 + i);
                    note_curved_edges(report, mesh.points, h, mids, vtk_hex20_edges);
                }
            } else if ((type == vtk_quad && n == 4) || (vtk_quadratic_quad_nodes(type) > 0 &&
                                                        n == vtk_quadratic_quad_nodes(type))) {
                mesh.surface_quads.push_back(
                    {{id(0), id(1), id(2), id(3)},
                     entity.empty() ? 1 : static_cast<std::int32_t>(entity[cell])});
            } else if (vtk_cell_dimension(type) == 3) {
                ++unsupported[static_cast<int>(type)];
            } else {
                ++skipped[static_cast<int>(type)];
            }
            start = end;
        }
    }
    tally_vtk_cells(unsupported, skipped, report);
    for (const auto& a : arrays)
        if (a.piece < 0 && a.section == "FieldData" && a.type == "String") {
            if (a.name == "BlockNames")
                read_names(dec.decode(a), mesh.block_names);
            else if (a.name == "SurfaceNames")
                read_names(dec.decode(a), mesh.surface_names);
        }
    return mesh;
}

} // namespace hexdual::io::detail
