# cmracd-config-docs: the key tables of docs/configuration*.md from config/'s
# declarations (config/doc_tables.hpp); scripts/config_docs.sh runs it, and
# ctest checks the docs with --check (config.docs_tables).
add_executable(cmracd-config-docs main.cpp)
target_link_libraries(cmracd-config-docs PRIVATE cmracd_config cmracd_warnings)
