//! Every rule's explain text names the spec whose wording it is.

use umbra_oracle::rule::Rule;

/// GL 4.6 §2.3.4.2 only defines the binary16 encoding; rounding to either neighbour is Vulkan's
/// "Floating-Point Format Conversions" and flushing denormals is GLSL 4.60 §4.7.1.
#[test]
fn float_conversion_cites_vulkan_and_glsl_not_gl_binary16() {
    let text = Rule::FloatConversion.describe();
    assert!(
        text.contains("Vulkan 1.3 Floating-Point Format Conversions"),
        "{text}"
    );
    assert!(text.contains("GLSL 4.60 §4.7.1"), "{text}");
    assert!(!text.contains("§2.3.4.2"), "{text}");
}

#[test]
fn a_rule_set_lists_its_rules_in_declaration_order() {
    use umbra_oracle::rule::Rules;
    let rules = Rules::NONE.with(Rule::FeedbackLoop).with(Rule::FillRuleTie);
    assert_eq!(
        rules.iter().collect::<Vec<_>>(),
        vec![Rule::FillRuleTie, Rule::FeedbackLoop]
    );
    assert_eq!(Rules::NONE.iter().count(), 0);
}
