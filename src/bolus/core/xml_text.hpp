// Escaping text for XML attributes and HTML (the five predefined entities), and back.
#pragma once

#include <cctype>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "bolus/core/error.hpp"

namespace bolus {

inline std::string xml_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

inline std::string xml_unescape(std::string_view text) {
    static constexpr std::pair<std::string_view, char> entities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
        bool replaced = false;
        if (text[i] == '&') {
            for (const auto& [entity, c] : entities) {
                if (text.substr(i, entity.size()) == entity) {
                    out += c;
                    i += entity.size();
                    replaced = true;
                    break;
                }
            }
        }
        if (!replaced) out += text[i++];
    }
    return out;
}

// Parses (InputError naming `where` for a malformed one) the attributes of one tag's body
// (`key="value" key="value"`).
inline std::vector<std::pair<std::string, std::string>> xml_attributes(std::string_view body,
                                                                       const std::string& where) {
    std::vector<std::pair<std::string, std::string>> attributes;
    std::size_t i = 0;
    auto skip_space = [&] {
        while (i < body.size() && std::isspace(static_cast<unsigned char>(body[i]))) ++i;
    };
    for (skip_space(); i < body.size(); skip_space()) {
        const std::size_t eq = body.find('=', i);
        if (eq == std::string_view::npos || eq + 1 >= body.size() || body[eq + 1] != '"')
            throw InputError(fmt::format("{}: malformed attribute in '{}'", where, body));
        const std::size_t close = body.find('"', eq + 2);
        if (close == std::string_view::npos)
            throw InputError(fmt::format("{}: unterminated attribute in '{}'", where, body));
        std::string key(body.substr(i, eq - i));
        while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
        attributes.emplace_back(std::move(key), xml_unescape(body.substr(eq + 2, close - eq - 2)));
        i = close + 1;
    }
    return attributes;
}

}  // namespace bolus
