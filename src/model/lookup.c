/* Name lookups every user would otherwise write by hand. Names are compared byte for byte (a name
 * may contain "\u0000", so the stored length counts, not strlen). */
#include "core/internal.h"

static bool ga__name_equals(const ga_string* name, const char* wanted, size_t wanted_length) {
    if (name->length != wanted_length) return false;
    return wanted_length == 0 || (name->data && memcmp(name->data, wanted, wanted_length) == 0);
}

int32_t ga_document_find_animation(const ga_document* document, const char* name) {
    if (!document || !name) return -1;
    const size_t length = strlen(name);
    for (uint32_t i = 0; i < document->animation_count && i <= (uint32_t)INT32_MAX; i++)
        if (ga__name_equals(&document->animations[i].name, name, length)) return (int32_t)i;
    return -1;
}

int32_t ga_document_find_node(const ga_document* document, const char* name) {
    if (!document || !name) return -1;
    const size_t length = strlen(name);
    for (uint32_t i = 0; i < document->node_count && i <= (uint32_t)INT32_MAX; i++)
        if (ga__name_equals(&document->nodes[i].name, name, length)) return (int32_t)i;
    return -1;
}
