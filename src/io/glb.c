/* GLB v2 container parsing.
 *
 * The container is walked like the Khronos validator's streaming reader so that codes and byte offsets
 * match its reports: a 12-byte header, then chunks (uint32 length, uint32 type, data). Every size is
 * compared in 64 bits against the bytes that are actually present, so no header value can cause a read
 * past the input or an allocation. Chunk data is referenced in place, never copied. */
#include "core/internal.h"

#include <stdarg.h>
#include <stdio.h>

#define GA__GLB_MAGIC 0x46546C67u /* "glTF" little-endian */
#define GA__GLB_VERSION 2u
#define GA__GLB_HEADER_SIZE 12u
#define GA__GLB_CHUNK_HEADER_SIZE 8u
#define GA__GLB_CHUNK_JSON 0x4E4F534Au /* "JSON" */
#define GA__GLB_CHUNK_BIN 0x004E4942u  /* "BIN\0" */

typedef struct ga_glb_reader {
    const uint8_t* data;
    uint64_t size;            /* bytes present */
    uint64_t declared_length; /* the header's length field */
    uint64_t position;        /* next byte to read */
    uint32_t chunk_index;
    bool has_json, has_bin;
    uint32_t errors; /* our own errors, independent of what the sink already holds */
    ga_diag_sink* sink;
    ga_glb_view* out;
} ga_glb_reader;

typedef enum ga_glb_step { GA_GLB_NEXT_CHUNK, GA_GLB_END, GA_GLB_ABORT } ga_glb_step;

static uint32_t ga__read_u32_le(const uint8_t* p) {
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* ga__report_offset is variadic, so the message is formatted here first. */
static void ga__glb_issue(ga_glb_reader* reader, ga_severity severity, const char* code, uint64_t offset,
                          const char* format, ...) __attribute__((format(printf, 5, 6)));
static void ga__glb_issue(ga_glb_reader* reader, ga_severity severity, const char* code, uint64_t offset,
                          const char* format, ...) {
    char message[160];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    if (severity == GA_SEVERITY_ERROR) reader->errors++;
    if (reader->sink) ga__report_offset(reader->sink, severity, code, (int64_t)offset, "%s", message);
}

bool ga__is_glb(const void* data, size_t size) { return data != NULL && size >= 4 && memcmp(data, "glTF", 4) == 0; }

/* Returns false when the header makes the rest of the container unreadable. */
static bool ga__glb_read_header(ga_glb_reader* reader) {
    if (reader->size < GA__GLB_HEADER_SIZE) {
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_UNEXPECTED_END_OF_HEADER", reader->size,
                      "Unexpected end of header.");
        return false;
    }
    uint32_t magic = ga__read_u32_le(reader->data);
    if (magic != GA__GLB_MAGIC) {
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_INVALID_MAGIC", 0, "Invalid GLB magic value (%u).", magic);
        return false;
    }
    uint32_t version = ga__read_u32_le(reader->data + 4);
    if (version != GA__GLB_VERSION) {
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_INVALID_VERSION", 4, "Invalid GLB version value %u.", version);
        return false;
    }
    reader->declared_length = ga__read_u32_le(reader->data + 8);
    if (reader->declared_length <= GA__GLB_HEADER_SIZE) {
        /* Not fatal: the validator keeps reading chunks and reports the mismatch at the end. */
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_LENGTH_TOO_SMALL", 8, "Declared GLB length (%llu) is too small.",
                      (unsigned long long)reader->declared_length);
    }
    reader->position = GA__GLB_HEADER_SIZE;
    return true;
}

/* `complete`: the chunk data is fully present; only then is it handed out as a view. */
static void ga__glb_take_json(ga_glb_reader* reader, uint64_t chunk_start, uint32_t length, bool complete) {
    if (length == 0)
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_EMPTY_CHUNK", chunk_start,
                      "Chunk (0x%08x) cannot have zero length.", GA__GLB_CHUNK_JSON);
    if (reader->has_json) {
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_DUPLICATE_CHUNK", chunk_start,
                      "Chunk of type 0x%08x has already been used.", GA__GLB_CHUNK_JSON);
        return;
    }
    reader->has_json = true;
    if (!complete) return;
    reader->out->json = reader->data + reader->position;
    reader->out->json_size = (size_t)length;
}

static void ga__glb_take_bin(ga_glb_reader* reader, uint64_t chunk_start, uint32_t length, bool complete) {
    if (length == 0)
        ga__glb_issue(reader, GA_SEVERITY_INFO, "GLB_EMPTY_BIN_CHUNK", chunk_start,
                      "Empty BIN chunk should be omitted.");
    if (reader->has_bin) {
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_DUPLICATE_CHUNK", chunk_start,
                      "Chunk of type 0x%08x has already been used.", GA__GLB_CHUNK_BIN);
        return;
    }
    /* A BIN chunk at index 0 already got GLB_UNEXPECTED_FIRST_CHUNK; the validator adds no second error. */
    if (reader->chunk_index > 1)
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_UNEXPECTED_BIN_CHUNK", chunk_start,
                      "BIN chunk must be the second chunk.");
    reader->has_bin = true;
    if (!complete) return;
    reader->out->bin = reader->data + reader->position;
    reader->out->bin_size = (size_t)length;
    reader->out->bin_offset = reader->position;
}

/* Checks the chunk header fields that do not depend on the chunk type. */
static void ga__glb_check_chunk_header(ga_glb_reader* reader, uint64_t chunk_start, uint32_t length, uint32_t type) {
    if (length % 4 != 0)
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_CHUNK_LENGTH_UNALIGNED", chunk_start,
                      "Length of 0x%08x chunk is not aligned to 4-byte boundaries.", type);
    if (reader->position + length > reader->declared_length) /* 64-bit: cannot wrap */
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_CHUNK_TOO_BIG", chunk_start,
                      "Chunk (0x%08x) length (%u) does not fit total GLB length.", type, length);
    if (reader->chunk_index == 0 && type != GA__GLB_CHUNK_JSON)
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_UNEXPECTED_FIRST_CHUNK", chunk_start,
                      "First chunk must be of JSON type. Found 0x%08x instead.", type);
}

static ga_glb_step ga__glb_read_chunk(ga_glb_reader* reader) {
    uint64_t remaining = reader->size - reader->position;
    if (remaining == 0) return GA_GLB_END;
    if (reader->position == reader->declared_length) {
        /* The declared stream is complete; whatever follows is ignored. */
        ga__glb_issue(reader, GA_SEVERITY_WARNING, "GLB_EXTRA_DATA", reader->position,
                      "Extra data after the end of GLB stream.");
        return GA_GLB_END;
    }
    if (remaining < GA__GLB_CHUNK_HEADER_SIZE) {
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_UNEXPECTED_END_OF_CHUNK_HEADER", reader->size,
                      "Unexpected end of chunk header.");
        return GA_GLB_ABORT;
    }
    uint64_t chunk_start = reader->position;
    uint32_t length = ga__read_u32_le(reader->data + chunk_start);
    uint32_t type = ga__read_u32_le(reader->data + chunk_start + 4);
    reader->position += GA__GLB_CHUNK_HEADER_SIZE;
    ga__glb_check_chunk_header(reader, chunk_start, length, type);
    bool complete = length <= reader->size - reader->position;

    if (type == GA__GLB_CHUNK_JSON) {
        ga__glb_take_json(reader, chunk_start, length, complete);
    } else if (type == GA__GLB_CHUNK_BIN) {
        ga__glb_take_bin(reader, chunk_start, length, complete);
    } else {
        /* The spec says unknown chunks MUST be ignored: warn and skip. */
        ga__glb_issue(reader, GA_SEVERITY_WARNING, "GLB_UNKNOWN_CHUNK_TYPE", chunk_start,
                      "Unknown GLB chunk type: 0x%08x.", type);
    }
    if (!complete) {
        ga__glb_issue(reader, GA_SEVERITY_ERROR, "GLB_UNEXPECTED_END_OF_CHUNK_DATA", reader->size,
                      "Unexpected end of chunk data.");
        return GA_GLB_ABORT;
    }
    reader->position += length;
    reader->chunk_index++;
    return GA_GLB_NEXT_CHUNK;
}

ga_result ga__glb_parse(const uint8_t* data, size_t size, ga_diag_sink* sink, ga_glb_view* out) {
    if (!out || (!data && size != 0)) return GA_ERROR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    static const uint8_t empty_input[1] = {0};
    ga_glb_reader reader;
    memset(&reader, 0, sizeof reader);
    reader.data = data ? data : empty_input;
    reader.size = (uint64_t)size;
    reader.sink = sink;
    reader.out = out;

    if (!ga__glb_read_header(&reader)) return GA_ERROR_INVALID_GLB;
    ga_glb_step step;
    do { step = ga__glb_read_chunk(&reader); } while (step == GA_GLB_NEXT_CHUNK);
    if (step == GA_GLB_ABORT) return GA_ERROR_INVALID_GLB; /* views of complete chunks stay set */
    if (reader.declared_length != reader.position)
        ga__glb_issue(&reader, GA_SEVERITY_ERROR, "GLB_LENGTH_MISMATCH", reader.position,
                      "Declared length (%llu) does not match GLB length (%llu).",
                      (unsigned long long)reader.declared_length, (unsigned long long)reader.position);
    /* Without a JSON chunk an error was always reported above (first chunk or length checks). */
    if (reader.errors > 0 || !reader.has_json) return GA_ERROR_INVALID_GLB;
    return GA_SUCCESS;
}
