//! The formula grammar of IPM files (what IPM readers evaluate): numbers, `pi`, the IPM's
//! variables ([`Vars`]), `+ - * /`, `^` or `**` (right-associative, binding tighter than a
//! sign, as the readers' Python-like evaluation has it), parentheses and `sin cos tan abs
//! sqrt`, names in any case. [`super::ipm`] writes only such formulas and reads nothing else.

/// The IPM's variables at a station (angles in radians).
#[derive(Debug, Clone, Copy)]
pub struct Vars {
    pub inc: f64,
    pub azm: f64,
    pub azt: f64,
    pub dip: f64,
    pub gtot: f64,
    pub mtot: f64,
    pub tmd: f64,
    pub tvd: f64,
}

/// A formula of the IPM grammar: numbers, the variables of [`Vars`] and `pi`, `+ - * /`,
/// `^` (or `**`, right-associative, binding tighter than a sign), parentheses and `sin
/// cos tan abs sqrt` — what IPM readers evaluate (names in any case).
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Num(f64),
    Var(usize),
    Neg(Box<Expr>),
    Bin(char, Box<Expr>, Box<Expr>),
    Call(usize, Box<Expr>),
}

const VARS: [&str; 8] = ["inc", "azm", "azt", "dip", "gtot", "mtot", "tmd", "tvd"];
const FUNCS: [&str; 5] = ["sin", "cos", "tan", "abs", "sqrt"];

impl Expr {
    /// Parses a formula; the message says where it stops making sense.
    pub fn parse(text: &str) -> std::result::Result<Expr, String> {
        let mut p = Parser { s: text.as_bytes(), at: 0 };
        let e = p.sum()?;
        p.space();
        match p.s.get(p.at) {
            None => Ok(e),
            Some(_) => Err(format!("unexpected {:?} at character {}", &text[p.at..], p.at + 1)),
        }
    }
    /// The value at a station.
    pub fn eval(&self, v: &Vars) -> f64 {
        match self {
            Expr::Num(x) => *x,
            Expr::Var(k) => [v.inc, v.azm, v.azt, v.dip, v.gtot, v.mtot, v.tmd, v.tvd][*k],
            Expr::Neg(a) => -a.eval(v),
            Expr::Bin(op, a, b) => {
                let (x, y) = (a.eval(v), b.eval(v));
                match op {
                    '+' => x + y,
                    '-' => x - y,
                    '*' => x * y,
                    '/' => x / y,
                    _ => x.powf(y),
                }
            }
            Expr::Call(f, a) => {
                let x = a.eval(v);
                [x.sin(), x.cos(), x.tan(), x.abs(), x.sqrt()][*f]
            }
        }
    }
}

struct Parser<'a> {
    s: &'a [u8],
    at: usize,
}

impl Parser<'_> {
    fn space(&mut self) {
        while self.s.get(self.at).is_some_and(|c| c.is_ascii_whitespace()) {
            self.at += 1;
        }
    }
    fn eat(&mut self, c: u8) -> bool {
        self.space();
        let hit = self.s.get(self.at) == Some(&c);
        self.at += usize::from(hit);
        hit
    }
    fn sum(&mut self) -> std::result::Result<Expr, String> {
        let mut e = self.product()?;
        loop {
            let op = if self.eat(b'+') {
                '+'
            } else if self.eat(b'-') {
                '-'
            } else {
                return Ok(e);
            };
            e = Expr::Bin(op, Box::new(e), Box::new(self.product()?));
        }
    }
    fn product(&mut self) -> std::result::Result<Expr, String> {
        let mut e = self.signed()?;
        loop {
            let op = if self.eat(b'*') {
                '*'
            } else if self.eat(b'/') {
                '/'
            } else {
                return Ok(e);
            };
            e = Expr::Bin(op, Box::new(e), Box::new(self.signed()?));
        }
    }
    fn signed(&mut self) -> std::result::Result<Expr, String> {
        if self.eat(b'-') {
            return Ok(Expr::Neg(Box::new(self.signed()?)));
        }
        if self.eat(b'+') {
            return self.signed();
        }
        let base = self.atom()?;
        self.space();
        let pow = self.s[self.at..].starts_with(b"**");
        if pow || self.eat(b'^') {
            self.at += if pow { 2 } else { 0 };
            return Ok(Expr::Bin('^', Box::new(base), Box::new(self.signed()?)));
        }
        Ok(base)
    }
    fn atom(&mut self) -> std::result::Result<Expr, String> {
        self.space();
        let start = self.at;
        if self.eat(b'(') {
            let e = self.sum()?;
            return if self.eat(b')') { Ok(e) } else { Err(format!("no ) for the ( at character {}", start + 1)) };
        }
        let word = |c: &u8| c.is_ascii_alphanumeric() || *c == b'_' || *c == b'.';
        while self.s.get(self.at).is_some_and(word) {
            self.at += 1;
        }
        let w = String::from_utf8_lossy(&self.s[start..self.at]).to_ascii_lowercase();
        if w.is_empty() {
            return Err(format!("expected a number, variable or ( at character {}", start + 1));
        }
        if w.starts_with(|c: char| c.is_ascii_digit() || c == '.') {
            // a number with an exponent: 2.5e-7
            if w.ends_with('e') && matches!(self.s.get(self.at), Some(b'-' | b'+')) {
                self.at += 1;
                while self.s.get(self.at).is_some_and(u8::is_ascii_digit) {
                    self.at += 1;
                }
            }
            let n = String::from_utf8_lossy(&self.s[start..self.at]).to_string();
            return n.parse().map(Expr::Num).map_err(|_| format!("{n:?} is not a number"));
        }
        if w == "pi" {
            return Ok(Expr::Num(std::f64::consts::PI));
        }
        if let Some(k) = VARS.iter().position(|v| *v == w) {
            return Ok(Expr::Var(k));
        }
        match FUNCS.iter().position(|f| *f == w) {
            Some(k) if self.eat(b'(') => {
                let e = self.sum()?;
                if self.eat(b')') {
                    Ok(Expr::Call(k, Box::new(e)))
                } else {
                    Err(format!("no ) for {w}( at character {}", start + 1))
                }
            }
            Some(_) => Err(format!("{w} without ( at character {}", start + 1)),
            None => Err(format!("unknown name {w:?} (variables {}; functions {})", VARS.join(" "), FUNCS.join(" "))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_and_where_a_formula_stops() {
        let v = Vars { inc: 0.0, azm: 0.0, azt: 0.0, dip: 0.0, gtot: 2.0, mtot: 1.0, tmd: 3.0, tvd: 4.0 };
        let at = |f: &str| Expr::parse(f).map(|e| e.eval(&v));
        assert_eq!(at("1 + tmd*tvd/gtot^2 - -1"), Ok(5.0));
        assert_eq!(at("-gtot^2"), Ok(-4.0));
        assert_eq!(at("2.5e-1 * 4"), Ok(1.0));
        assert_eq!(at("sin(inc)) + 1"), Err("unexpected \") + 1\" at character 9".into()));
        assert_eq!(at("sqrt 4"), Err("sqrt without ( at character 1".into()));
    }
}
