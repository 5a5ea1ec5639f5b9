// glslang_backend.cpp - the one translation unit that includes glslang and SPIRV-Tools.
#include "brume/codegen/shader_tools.hpp"

#include <chrono>
#include <cstdlib>
#include <mutex>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <spirv-tools/libspirv.hpp>
#include <spirv-tools/linker.hpp>
#include <spirv-tools/optimizer.hpp>

namespace brume::codegen::shader_tools {

namespace {

EShLanguage language(Stage s) {
    switch (s) {
        case Stage::Vertex:
            return EShLangVertex;
        case Stage::Fragment:
            return EShLangFragment;
        case Stage::Compute:
            return EShLangCompute;
    }
    return EShLangFragment;
}

std::string shader_log(glslang::TShader& shader) {
    std::string log = shader.getInfoLog();
    const std::string debug = shader.getInfoDebugLog();
    if (!debug.empty()) log += debug;
    return log;
}

/// Parses and links one shader; Vulkan rules when `vulkan`.
struct Compiled {
    bool ok = false;
    std::string log;
};

Compiled parse_and_link(const std::string& source, Stage stage, bool vulkan,
                        const std::string& entry, std::vector<std::uint32_t>* spirv) {
    initialize();
    const EShLanguage lang = language(stage);
    glslang::TShader shader(lang);
    const char* text = source.c_str();
    shader.setStrings(&text, 1);
    EShMessages messages = EShMsgDefault;
    if (vulkan) {
        shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
        shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_0);
        shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_0);
        messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
        if (!entry.empty() && entry != "main") {
            shader.setEntryPoint(entry.c_str());
            shader.setSourceEntryPoint("main");
        }
    }
    Compiled c;
    const int default_version = vulkan ? 450 : 300;
    const EProfile default_profile = vulkan ? ENoProfile : EEsProfile;
    if (!shader.parse(GetDefaultResources(), default_version, default_profile, false, false,
                      messages)) {
        c.log = shader_log(shader);
        return c;
    }
    c.log = shader_log(shader);
    glslang::TProgram program;
    program.addShader(&shader);
    if (!program.link(messages)) {
        c.log += program.getInfoLog();
        c.log += program.getInfoDebugLog();
        return c;
    }
    if (spirv != nullptr) {
        glslang::SpvOptions options;
        options.generateDebugInfo = false;
        options.disableOptimizer = true;
        options.validate = false;  // validated separately with SPIRV-Tools
        spv::SpvBuildLogger logger;
        glslang::GlslangToSpv(*program.getIntermediate(lang), *spirv, &logger, &options);
        const std::string msgs = logger.getAllMessages();
        if (!msgs.empty()) c.log += msgs;
    }
    c.ok = true;
    return c;
}

void warm_up(const char* source, EShLanguage lang, bool vulkan) {
    glslang::TShader shader(lang);
    shader.setStrings(&source, 1);
    EShMessages messages = EShMsgDefault;
    if (vulkan) {
        shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
        shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_0);
        shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_0);
        messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
    }
    shader.parse(GetDefaultResources(), vulkan ? 450 : 300, vulkan ? ENoProfile : EEsProfile, false,
                 false, messages);
}

}  // namespace

double initialize() {
    static std::once_flag once;
    double spent = 0;
    std::call_once(once, [&] {
        const auto t0 = std::chrono::steady_clock::now();
        glslang::InitializeProcess();
        std::atexit([] { glslang::FinalizeProcess(); });
        // glslang builds its built-in symbol tables on the first parse of each version,
        // profile and stage, and keeps them for the process: build the two this tool uses
        // now, so that start-up is reported apart from the work on each shader.
        warm_up(
            "#version 300 es\nprecision highp float;\nout vec4 c;\nvoid main() { c = vec4(0.0); "
            "}\n",
            EShLangFragment, false);
        warm_up("#version 450\nlayout(local_size_x = 1) in;\nvoid main() {}\n", EShLangCompute,
                true);
        spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    });
    return spent;
}

Check check_glsl_es(const std::string& source, Stage stage) {
    Compiled c = parse_and_link(source, stage, false, "", nullptr);
    return {c.ok, c.log};
}

Check check_vulkan_glsl(const std::string& source, Stage stage) {
    Compiled c = parse_and_link(source, stage, true, "", nullptr);
    return {c.ok, c.log};
}

bool compile_spirv(const std::string& source, Stage stage, const std::string& entry_point,
                   std::vector<std::uint32_t>& words, std::string& log) {
    words.clear();
    Compiled c = parse_and_link(source, stage, true, entry_point, &words);
    log = c.log;
    return c.ok && !words.empty();
}

Check validate_spirv(const std::vector<std::uint32_t>& words) {
    spvtools::SpirvTools tools(SPV_ENV_VULKAN_1_0);
    std::string log;
    tools.SetMessageConsumer(
        [&](spv_message_level_t, const char*, const spv_position_t& pos, const char* msg) {
            log += "word " + std::to_string(pos.index) + ": " + msg + "\n";
        });
    const bool ok = tools.Validate(words.data(), words.size());
    return {ok, log};
}

bool link_spirv(const std::vector<std::vector<std::uint32_t>>& modules,
                std::vector<std::uint32_t>& out, std::string& log) {
    spvtools::Context context(SPV_ENV_VULKAN_1_0);
    context.SetMessageConsumer([&](spv_message_level_t, const char*, const spv_position_t&,
                                   const char* msg) { log += std::string(msg) + "\n"; });
    out.clear();
    spvtools::LinkerOptions options;
    return spvtools::Link(context, modules, &out, options) == SPV_SUCCESS;
}

bool optimize_spirv(const std::vector<std::uint32_t>& words, std::vector<std::uint32_t>& out,
                    std::string& log) {
    spvtools::Optimizer opt(SPV_ENV_VULKAN_1_0);
    opt.SetMessageConsumer([&](spv_message_level_t, const char*, const spv_position_t&,
                               const char* msg) { log += std::string(msg) + "\n"; });
    opt.RegisterPerformancePasses();
    out.clear();
    return opt.Run(words.data(), words.size(), &out);
}

std::size_t instruction_count(const std::vector<std::uint32_t>& words) {
    std::size_t n = 0;
    for (std::size_t at = 5; at < words.size(); ++n) {
        const std::uint32_t length = words[at] >> 16;
        if (length == 0) break;
        at += length;
    }
    return n;
}

std::string disassemble(const std::vector<std::uint32_t>& words) {
    spvtools::SpirvTools tools(SPV_ENV_VULKAN_1_0);
    std::string text;
    tools.Disassemble(words, &text, SPV_BINARY_TO_TEXT_OPTION_FRIENDLY_NAMES);
    return text;
}

std::vector<std::string> entry_points(const std::vector<std::uint32_t>& words) {
    std::vector<std::string> names;
    if (words.size() < 5) return names;
    for (std::size_t i = 5; i < words.size();) {
        const std::uint32_t count = words[i] >> 16, opcode = words[i] & 0xffffu;
        if (count == 0 || i + count > words.size()) break;
        if (opcode == 15 && count >= 4) {  // OpEntryPoint: model, id, name (literal string)
            std::string s;
            for (std::size_t w = i + 3; w < i + count; ++w) {
                bool end = false;
                for (int b = 0; b < 4; ++b) {
                    const char ch = static_cast<char>((words[w] >> (8 * b)) & 0xffu);
                    if (ch == '\0') {
                        end = true;
                        break;
                    }
                    s += ch;
                }
                if (end) break;
            }
            names.push_back(s);
        }
        i += count;
    }
    return names;
}

}  // namespace brume::codegen::shader_tools
